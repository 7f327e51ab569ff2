#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "messages/reference.h"

namespace deltabench::messages {

/// A steady flight condition held before the first Update (Controller::Trim): what a flight
/// computer that has been flying there for a while would know. Frames as Observation.
/// Built by the bench from the trim solver (physics/trim.h) and the reference at t.
struct TrimPoint {
  double t{0.0};                                            ///< s, time of the first Update
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m, base position (W)
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};            ///< m/s, base velocity (W), 0 at a trim
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< trim attitude, body -> world
  double thrust{0.0};                                       ///< N, collective along +z_B
  /// rad/s, rotor speeds at the trim (= the flight computer's last motor commands)
  Eigen::Vector4d motor_omega{Eigen::Vector4d::Zero()};
  /// N, W: steady external force on the vehicle besides thrust and weight (mean-wind drag
  /// on rotors, base, arm and payload)
  Eigen::Vector3d force_W{Eigen::Vector3d::Zero()};
  /// N m, B: steady external moment about the base origin besides the rotors' (drag
  /// moments and the weight moments of the arm and payload about the base origin)
  Eigen::Vector3d torque_B{Eigen::Vector3d::Zero()};
  Eigen::Vector3d servo_q{Eigen::Vector3d::Zero()};  ///< rad, arm joint angles at the trim
  Reference reference;                               ///< the planner's reference at t
};

}  // namespace deltabench::messages
