#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace deltabench::messages {

// What a state estimator (estimator/state_estimator.h) is given: the IMU (body frame B,
// FLU), the delayed motion-capture pose (world frame W, ENU) and, for a trimmed start, a
// known state to start from. Frames and units as in messages/observation.h; gravity acts
// along -z_W.

/// One IMU sample: a point sample of the specific force and body rates at `stamp`.
struct ImuInput {
  double stamp{0.0};  ///< s, time of the sample
  /// m/s^2, R_WB^T (a_WB + g z_W) plus bias and noise, frame B
  Eigen::Vector3d specific_force_B{0.0, 0.0, 9.81};
  Eigen::Vector3d omega_B{Eigen::Vector3d::Zero()};  ///< rad/s, body rates plus bias and noise
};

/// One motion-capture pose. It is handed to the estimator when it arrives, after the
/// system's latency; `stamp` is the time at which the pose was true (the exposure time).
struct PoseInput {
  double stamp{0.0};                                        ///< s, exposure time
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m, base position in W
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body -> world
  bool has_attitude{true};  ///< false: q_WB carries nothing (position-only tracker)
  /// m/s, world: the motion-capture system's own velocity, where it streams one. Only the
  /// `raw` estimator reads it (to pass it through unchanged); the filters ignore it.
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};
  bool has_velocity{false};  ///< whether v_WB is set
};

/// A known state to start from: the base at rest in steady flight (a trimmed start), as a
/// flight computer that has been flying there for a while would have estimated it.
struct StartState {
  double stamp{0.0};                                        ///< s, when it holds
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m, world
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};            ///< m/s, world
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body -> world
  Eigen::Vector3d gyro_bias_B{Eigen::Vector3d::Zero()};     ///< rad/s, B
  Eigen::Vector3d accel_bias_B{Eigen::Vector3d::Zero()};    ///< m/s^2, B
};

}  // namespace deltabench::messages
