#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace deltabench::messages {

// The outputs of the vehicle's sensor models (physics/sensors.h), as the bench reads them
// to feed the state estimator and the controller's Observation. Frames as in
// messages/observation.h.

/// One IMU output.
struct ImuSample {
  double stamp{-1.0};                                ///< s, time of the sample; -1 before the first
  Eigen::Vector3d specific_force_B{0.0, 0.0, 9.81};  ///< m/s^2, R_WB^T (a_WB + g z_W) + noise
  Eigen::Vector3d omega_B{Eigen::Vector3d::Zero()};  ///< rad/s, body rates + noise
};

/// One motion-capture output.
struct MocapSample {
  double stamp{-1.0};  ///< s, time at which the pose was true; -1 before the first
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body -> world
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};            ///< m/s, world
};

/// One servo-encoder output (three servos).
struct EncoderSample {
  double stamp{-1.0};                              ///< s; -1 before the first
  Eigen::Vector3d q{Eigen::Vector3d::Zero()};      ///< rad, joint angles
  Eigen::Vector3d q_dot{Eigen::Vector3d::Zero()};  ///< rad/s, joint rates
};

}  // namespace deltabench::messages
