#pragma once

#include <Eigen/Core>

namespace deltabench::messages {

/// What the controller returns: collective thrust and body rates for the shared rate
/// loop, and servo velocity commands for the arm.
struct Command {
  double thrust{0.0};                                   ///< N, collective, along +z_B
  Eigen::Vector3d body_rates{Eigen::Vector3d::Zero()};  ///< rad/s, desired, B
  /// Optional body-torque feed-forward for the rate loop [N m, B] (zero if unused).
  Eigen::Vector3d torque_ff{Eigen::Vector3d::Zero()};
  Eigen::Vector3d servo_velocity{Eigen::Vector3d::Zero()};  ///< rad/s
};

}  // namespace deltabench::messages
