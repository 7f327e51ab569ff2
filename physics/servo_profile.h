#pragma once

#include "physics/vehicle_config.h"

namespace deltabench::physics {

/// The velocity profile of a Dynamixel-like servo in velocity mode: the command is
/// clamped to +-velocity_limit and the profile velocity moves toward it at no more than
/// profile_acceleration. The profile velocity is the set-point of the servo's velocity
/// loop (in the physics: a torque-limited hinge motor inside the constraint solver).
class ServoProfile {
 public:
  /// `config` must already be validated; `dt` [s] is the physics step.
  ServoProfile(const ServoConfig& config, double dt) : config_(config), dt_(dt) {}

  /// Velocity command [rad/s], clamped to +-velocity_limit; held until changed.
  void SetCommand(double q_dot_cmd);
  /// Advances the profile one step and returns the new profile velocity [rad/s].
  double Advance();

  [[nodiscard]] double command() const { return command_; }
  [[nodiscard]] double velocity() const { return velocity_; }

 private:
  ServoConfig config_;
  double dt_;
  double command_{0.0};
  double velocity_{0.0};
};

}  // namespace deltabench::physics
