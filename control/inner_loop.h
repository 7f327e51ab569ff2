#pragma once

#include <Eigen/Core>

#include "control/controller.h"
#include "control/mixer.h"
#include "control/rate_controller.h"
#include "control/vehicle_model.h"

namespace deltabench::control {

/// The inner loop shared by every controller (built-in or plug-in): the PX4-style body-rate
/// controller and the mixer, with the mixer's saturation report fed back to the rate
/// controller's anti-windup. The bench runs it at RateControllerConfig::rate on the latest
/// gyro sample.
class InnerLoop {
 public:
  /// Throws std::invalid_argument for a bad config or vehicle belief.
  InnerLoop(const RateControllerConfig& rate, const MixerConfig& mixer, const VehicleModel& vehicle);

  /// One rate-loop step: the controller's command (thrust, body rates, torque feed-forward)
  /// and the gyro [rad/s, B] -> motor speed commands with the mixer's report.
  const MixerResult& Update(const Command& command, const Eigen::Vector3d& omega_B, double dt);

  void Reset();
  /// Starts at the trim: the rate integrator holds the body torque the trim's rotor speeds
  /// produce (the believed mixer's forward map of trim.motor_omega) less the controller's
  /// torque feed-forward `torque_ff_B` [N m] (its first command's), so the first step at the
  /// trim (zero rate error) gives the trim's rotor speeds back. Call before the first Update.
  void Trim(const TrimPoint& trim, const Eigen::Vector3d& torque_ff_B = Eigen::Vector3d::Zero());
  [[nodiscard]] const MixerResult& last() const { return last_; }
  [[nodiscard]] const RateController& rate() const { return rate_; }

 private:
  RateController rate_;
  Mixer mixer_;
  MixerResult last_;
};

}  // namespace deltabench::control
