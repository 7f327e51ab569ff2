#include "control/inner_loop.h"

namespace deltabench::control {

InnerLoop::InnerLoop(const RateControllerConfig& rate, const MixerConfig& mixer,
                     const VehicleModel& vehicle)
    : rate_(rate, vehicle), mixer_(vehicle, mixer) {}

const MixerResult& InnerLoop::Update(const Command& command, const Eigen::Vector3d& omega_B,
                                     double dt) {
  const Eigen::Vector3d torque = rate_.Update(command.body_rates, omega_B, dt, command.torque_ff);
  last_ = mixer_.Mix(command.thrust, torque);
  rate_.SetSaturation(last_.saturation);
  return last_;
}

void InnerLoop::Trim(const TrimPoint& trim, const Eigen::Vector3d& torque_ff_B) {
  Reset();
  const Eigen::Vector4d wrench = mixer_.Wrench(trim.motor_omega);
  rate_.Trim(wrench.tail<3>() - torque_ff_B);
}

void InnerLoop::Reset() {
  rate_.Reset();
  last_ = MixerResult{};
}

}  // namespace deltabench::control
