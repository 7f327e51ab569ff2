#include "control/controller_factory.h"

#include <sstream>
#include <stdexcept>

namespace deltabench::control {
namespace {

void Require(bool ok, const char* key, double value, const char* expected) {
  if (ok) return;
  std::ostringstream message;
  message << "key " << key << " = " << value << ", expected " << expected;
  throw std::invalid_argument(message.str());
}

}  // namespace

void ValidateControllerConfig(const ControllerConfig& config) {
  const VehicleModel& v = config.vehicle;
  Require(v.mass > 0.0, "believed vehicle mass", v.mass, "> 0 kg");
  Require(v.payload_mass >= 0.0, "believed payload mass", v.payload_mass, ">= 0 kg");
  for (int a = 0; a < 3; ++a) {
    Require(v.inertia_diag(a) > 0.0, "believed inertia", v.inertia_diag(a), "> 0 kg m^2");
  }
  Require(v.arm_length > 0.0, "quad.arm_length", v.arm_length, "> 0 m");
  Require(v.k_f > 0.0, "believed k_f", v.k_f, "> 0 N/(rad/s)^2");
  Require(v.km_over_kf > 0.0, "quad.km_over_kf", v.km_over_kf, "> 0 m");
  Require(v.omega_min >= 0.0, "quad.omega_min", v.omega_min, ">= 0 rad/s");
  Require(v.omega_max > v.omega_min, "quad.omega_max", v.omega_max, "> quad.omega_min");
  Require(v.gravity > 0.0, "world.gravity", v.gravity, "> 0 m/s^2");
  Require(config.outer_loop_rate > 0.0 && config.outer_loop_rate <= config.rate.rate,
          "controller.outer_loop_rate", config.outer_loop_rate,
          "in (0, rate_loop.rate] Hz");
  Require(config.arm.kp >= 0.0, "arm_control.kp", config.arm.kp, ">= 0 1/s");
  Require(config.arm.kd >= 0.0 && config.arm.kd < 1.0, "arm_control.kd", config.arm.kd, "in [0, 1)");
  Require(config.arm.velocity_limit > 0.0, "arm_control.velocity_limit", config.arm.velocity_limit,
          "> 0 rad/s");
  Require(config.px4.tilt_max > 0.0 && config.px4.tilt_max < M_PI / 2.0, "px4.tilt_max",
          config.px4.tilt_max, "in (0, pi/2) rad");
  Require(config.px4.hover_thrust < 1.0, "px4.hover_thrust", config.px4.hover_thrust,
          "< 1 (fraction of the max thrust; <= 0: from the vehicle mass)");
  ValidateHoverThrustEstimatorConfig(config.px4.hte, "px4.hte");
}

std::vector<std::string> ControllerNames() {
  return {"px4", "ndob", "ndob_hpf", "eso", "reference_outer", "ndob_hpf_plus"};
}

std::unique_ptr<Controller> MakeController(const std::string& name,
                                           const ControllerConfig& config) {
  ValidateControllerConfig(config);
  if (name == "px4") {
    return std::make_unique<Px4Controller>(config.px4, config.arm, config.vehicle,
                                           config.outer_loop_rate);
  }
  for (const DisturbanceMode mode :
       {DisturbanceMode::kNone, DisturbanceMode::kNdob, DisturbanceMode::kNdobHpf,
        DisturbanceMode::kNdobHpfPlus, DisturbanceMode::kEso}) {
    if (name == DisturbanceModeName(mode)) {
      return std::make_unique<ReferenceController>(mode, config.reference_method, config.arm,
                                                   config.vehicle, config.outer_loop_rate);
    }
  }
  std::ostringstream message;
  message << "unknown controller '" << name << "'; valid names:";
  for (const std::string& valid : ControllerNames()) message << ' ' << valid;
  throw std::invalid_argument(message.str());
}

}  // namespace deltabench::control
