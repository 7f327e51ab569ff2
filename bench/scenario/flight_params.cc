// Keys of the flight computer: controller choice and gains, the controller's belief of
// the vehicle, sensors, and the episode's termination bounds.

#include <limits>

#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario_params.h"

namespace deltabench::bench {
namespace {

/// A number or the word "truth" (stored as NaN: the controller is told the true value).
template <typename F>
Param BeliefParam(std::string key, F acc, double lo, double hi, std::string unit,
                  std::string help) {
  return NumberOrWordParam(std::move(key), acc, Range{lo, hi}, "truth", std::move(unit),
                           std::move(help));
}

/// One key of a double field of a sub-configuration (a table row of the Add*Keys below).
template <typename Sub>
struct FieldKey {
  const char* key;
  double Sub::*field;
  Range range;
  const char* unit;
  const char* help;
};

/// Adds `prefix` + key for each row, reaching the field through `sub(config)`; the help is
/// `scope(key)` + the row's help.
template <typename Sub, std::size_t N, typename GetSub, typename Scope>
void AddFieldKeys(ParamTable* t, const std::string& prefix, GetSub sub,
                  const FieldKey<Sub> (&rows)[N], Scope scope) {
  for (const FieldKey<Sub>& row : rows) {
    const auto field = row.field;
    t->Add(DoubleParam(prefix + row.key, [sub, field](auto& c) -> auto& { return sub(c).*field; },
                       row.range, row.unit, scope(std::string(row.key)) + row.help));
  }
}

// The reference method's controllers ("ndob", "ndob_hpf", "eso"): one key per field of
// control::ReferenceControllerConfig, named as the field (so that the cross-field checks of
// ValidateReferenceControllerConfig name the key). Ranges here are the plausible ones; the
// checks that depend on other keys (outer_loop_rate, thrust_min < thrust_max) are made by
// ValidateScenario.
// the controllers of the reference method's outer loop
constexpr const char* kEveryReference = "reference_outer, ndob, ndob_hpf, ndob_hpf_plus, eso: ";

void RegisterReferenceMethod(ParamTable* t) {
  using control::ReferenceControllerConfig;
  static const FieldKey<ReferenceControllerConfig> numbers[] = {
      {"xy_pos_p", &ReferenceControllerConfig::xy_pos_p, {0.0, 50.0}, "1/s",
       "position P, horizontal: v_cmd = v_d + K_pp (p_d - p)"},
      {"z_pos_p", &ReferenceControllerConfig::z_pos_p, {0.0, 50.0}, "1/s", "position P, vertical"},
      {"xy_vel_p", &ReferenceControllerConfig::xy_vel_p, {0.001, 50.0}, "1/s",
       "velocity P, horizontal"},
      {"z_vel_p", &ReferenceControllerConfig::z_vel_p, {0.001, 50.0}, "1/s", "velocity P, vertical"},
      {"xy_vel_i", &ReferenceControllerConfig::xy_vel_i, {0.0, 50.0}, "1/s^2",
       "velocity I, horizontal"},
      {"z_vel_i", &ReferenceControllerConfig::z_vel_i, {0.0, 50.0}, "1/s^2", "velocity I, vertical"},
      {"xy_vel_d", &ReferenceControllerConfig::xy_vel_d, {0.0, 10.0}, "",
       "velocity D (on the measured acceleration), horizontal"},
      {"z_vel_d", &ReferenceControllerConfig::z_vel_d, {0.0, 10.0}, "", "velocity D, vertical"},
      {"acc_cutoff_hz", &ReferenceControllerConfig::acc_cutoff_hz, {0.0, 500.0}, "Hz",
       "first-order low-pass on the measured acceleration of the D term (0: none)"},
      {"integral_limit", &ReferenceControllerConfig::integral_limit, {0.0, 50.0}, "m/s^2",
       "per-axis clamp of the velocity integral term"},
      {"xy_vel_max", &ReferenceControllerConfig::xy_vel_max, {0.01, 50.0}, "m/s",
       "horizontal velocity command limit (norm)"},
      {"z_vel_max", &ReferenceControllerConfig::z_vel_max, {0.01, 50.0}, "m/s",
       "vertical velocity command limit"},
      {"xy_acc_max", &ReferenceControllerConfig::xy_acc_max, {0.01, 100.0}, "m/s^2",
       "horizontal acceleration command limit (norm)"},
      {"z_acc_max_up", &ReferenceControllerConfig::z_acc_max_up, {0.01, 100.0}, "m/s^2",
       "upward acceleration command limit"},
      {"z_acc_max_down", &ReferenceControllerConfig::z_acc_max_down, {0.01, 8.99}, "m/s^2",
       "downward acceleration command limit (below g)"},
      {"tilt_max", &ReferenceControllerConfig::tilt_max, {0.05, 1.5}, "rad",
       "largest angle of the thrust axis from the vertical"},
      {"thrust_min", &ReferenceControllerConfig::thrust_min, {0.0, 1.0}, "",
       "collective thrust floor, fraction of the maximum (< thrust_max)"},
      {"thrust_max", &ReferenceControllerConfig::thrust_max, {0.01, 1.0}, "",
       "collective thrust ceiling, fraction of the maximum"},
      {"compensation_max", &ReferenceControllerConfig::compensation_max, {0.0, 100.0}, "m/s^2",
       "norm clamp of the disturbance compensation (0: the estimate is not fed forward)"},
      {"ndob_gain", &ReferenceControllerConfig::ndob_gain, {0.001, 1000.0}, "kg/s",
       "NDOB gain c (the estimate's time constant is m / c)"},
      {"ndob_cutoff_hz", &ReferenceControllerConfig::ndob_cutoff_hz, {0.01, 500.0}, "Hz",
       "Butterworth low-pass on the NDOB estimate (< outer_loop_rate / 2)"},
      {"eso_bandwidth", &ReferenceControllerConfig::eso_bandwidth, {0.01, 1000.0}, "rad/s",
       "ESO bandwidth omega_0 (per axis)"},
      {"effector_acc_cutoff_hz", &ReferenceControllerConfig::effector_acc_cutoff_hz, {0.01, 500.0},
       "Hz", "low-pass on the differentiated end-effector velocity"},
      {"effector_high_pass_hz", &ReferenceControllerConfig::effector_high_pass_hz, {0.01, 500.0},
       "Hz", "split between the NDOB band and the end-effector high band"},
      {"effector_moving_mass", &ReferenceControllerConfig::effector_moving_mass, {0.0, 10.0}, "kg",
       "believed mass moving with the platform besides the payload"},
  };
  AddFieldKeys(
      t, "reference_method.", [](auto& c) -> auto& { return c.control.reference_method; },
      numbers, [](const std::string& key) {
        return std::string(key.rfind("ndob_", 0) == 0       ? "ndob, ndob_hpf, ndob_hpf_plus: "
                           : key.rfind("eso_", 0) == 0      ? "eso: "
                           : key.rfind("effector_", 0) == 0 ? "ndob_hpf, ndob_hpf_plus: "
                                                            : kEveryReference);
      });
  static const FieldKey<control::AttitudeGains> attitude[] = {
      {"roll_p", &control::AttitudeGains::roll_p, {0.0, 50.0}, "1/s", "attitude P, roll"},
      {"pitch_p", &control::AttitudeGains::pitch_p, {0.0, 50.0}, "1/s", "attitude P, pitch"},
      {"yaw_p", &control::AttitudeGains::yaw_p, {0.0, 50.0}, "1/s", "attitude P, yaw"},
      {"yaw_weight", &control::AttitudeGains::yaw_weight, {0.01, 1.0}, "",
       "yaw weight of the attitude error (tilt priority)"},
  };
  AddFieldKeys(
      t, "reference_method.attitude.",
      [](auto& c) -> auto& { return c.control.reference_method.attitude; }, attitude,
      [](const std::string&) { return std::string(kEveryReference); });
  t->Add(Vec3Param("reference_method.rate_max",
                   [](auto& c) -> auto& { return c.control.reference_method.rate_max; }, 0.01,
                   100.0, "rad/s",
                   std::string(kEveryReference) + "body-rate command limits roll,pitch,yaw"));
  t->Add(BoolParam("reference_method.rate_feedforward",
                   [](auto& c) -> auto& { return c.control.reference_method.rate_feedforward; },
                   std::string(kEveryReference) + "add the flatness body rates (reference jerk)"));
  t->Add(ChoiceParam<control::NdobAttitude>(
      "reference_method.ndob_attitude",
      [](auto& c) -> auto& { return c.control.reference_method.ndob_attitude; },
      {{"measured", control::NdobAttitude::kMeasured},
       {"commanded", control::NdobAttitude::kCommanded}},
      "ndob, ndob_hpf, ndob_hpf_plus: attitude of the NDOB's thrust model (measured, or the previous "
      "commanded one: the attitude error is lumped into the force estimate)"));
  t->Add(BoolParam("reference_method.ndob_motor_lag",
                   [](auto& c) -> auto& { return c.control.reference_method.ndob_motor_lag; },
                   "ndob, ndob_hpf, ndob_hpf_plus, eso: model the motor lag on the thrust the NDOB (the "
                   "ESO's input) believes applied"));
  t->Add(ChoiceParam<control::EffectorHighPass>(
      "reference_method.effector_high_pass",
      [](auto& c) -> auto& { return c.control.reference_method.effector_high_pass; },
      {{"complementary", control::EffectorHighPass::kComplementary},
       {"butterworth", control::EffectorHighPass::kButterworth}},
      "ndob_hpf, ndob_hpf_plus: high-pass of the end-effector force (complementary = 1 - the Butterworth "
      "low-pass, or a plain Butterworth high-pass)"));
  t->Add(ChoiceParam<double>(
      "reference_method.effector_sign",
      [](auto& c) -> auto& { return c.control.reference_method.effector_sign; },
      {{"1", 1.0}, {"-1", -1.0}},
      "ndob_hpf, ndob_hpf_plus: +1 applies the reaction -HP(f_end) (docs/model.md §6.2), -1 flips it (tests only)"));
  t->Add(BoolParam("reference_method.force_feedforward",
                   [](auto& c) -> auto& { return c.control.reference_method.force_feedforward; },
                   "ndob_hpf, ndob_hpf_plus: subtract the end-effector high band f_high / m_B (false: "
                   "ndob_hpf is ndob)"));
  t->Add(BoolParam("reference_method.torque_feedforward",
                   [](auto& c) -> auto& { return c.control.reference_method.torque_feedforward; },
                   "ndob_hpf_plus only (beyond the study; no effect on ndob_hpf): send the moment of "
                   "f_high about the body origin as rate-loop torque feed-forward"));
  t->Add(BoolParam(
      "reference_method.weight_moment_feedforward",
      [](auto& c) -> auto& { return c.control.reference_method.weight_moment_feedforward; },
      "ndob_hpf_plus only (beyond the study; no effect on ndob_hpf): cancel the moment of "
      "the believed payload's apparent weight about the body origin (torque feed-forward)"));
}

void RegisterController(ParamTable* t) {
  t->Add(ChoiceParam<std::string>(
      "controller.name", [](auto& c) -> auto& { return c.controller; },
      [] {
        std::vector<std::pair<std::string, std::string>> names;
        for (const std::string& n : control::ControllerNames()) names.emplace_back(n, n);
        names.emplace_back("plugin", "plugin");
        names.emplace_back("external", "external");
        return names;
      }(),
      "controller under test: a built-in one, 'plugin' for the plug-in at controller.plugin, or "
      "'external' for one the embedding program supplies (a Python controller object)"));
  t->Add(TextParam(
      "controller.plugin", [](auto& c) -> auto& { return c.controller_plugin; },
      "controller plug-in (.so, control/plugin_abi.h) flown when controller.name = plugin; "
      "its keys are the [plugin] section (docs/controllers.md)",
      /*allow_empty=*/true));
  t->Add(DoubleParam("controller.outer_loop_rate",
                     [](auto& c) -> auto& { return c.control.outer_loop_rate; }, 10.0, 1000.0, "Hz",
                     "position / velocity loop rate"));
  t->Add(BoolParam("controller.airmode", [](auto& c) -> auto& { return c.control.mixer.airmode; },
                   "mixer may raise the collective to keep roll/pitch authority (PX4 airmode)"));

  // PX4 cascade gains (PX4 parameter names in the help)
  static const FieldKey<control::Px4Config> gains[] = {
      {"xy_p", &control::Px4Config::xy_p, {0.0, 50.0}, "1/s", "MPC_XY_P"},
      {"z_p", &control::Px4Config::z_p, {0.0, 50.0}, "1/s", "MPC_Z_P"},
      {"xy_vel_p", &control::Px4Config::xy_vel_p, Above(0.0, 50.0), "1/s", "MPC_XY_VEL_P_ACC"},
      {"xy_vel_i", &control::Px4Config::xy_vel_i, {0.0, 50.0}, "1/s^2", "MPC_XY_VEL_I_ACC"},
      {"xy_vel_d", &control::Px4Config::xy_vel_d, {0.0, 10.0}, "", "MPC_XY_VEL_D_ACC"},
      {"z_vel_p", &control::Px4Config::z_vel_p, {0.0, 50.0}, "1/s", "MPC_Z_VEL_P_ACC"},
      {"z_vel_i", &control::Px4Config::z_vel_i, {0.0, 50.0}, "1/s^2", "MPC_Z_VEL_I_ACC"},
      {"z_vel_d", &control::Px4Config::z_vel_d, {0.0, 10.0}, "", "MPC_Z_VEL_D_ACC"},
      {"xy_vel_max", &control::Px4Config::xy_vel_max, {0.01, 50.0}, "m/s", "MPC_XY_VEL_MAX"},
      {"z_vel_max_up", &control::Px4Config::z_vel_max_up, {0.01, 50.0}, "m/s", "MPC_Z_VEL_MAX_UP"},
      {"z_vel_max_down", &control::Px4Config::z_vel_max_down, {0.01, 50.0}, "m/s",
       "MPC_Z_VEL_MAX_DN"},
      {"tilt_max", &control::Px4Config::tilt_max, {0.05, 1.5}, "rad", "MPC_TILTMAX_AIR"},
      {"roll_p", &control::Px4Config::roll_p, {0.0, 50.0}, "1/s", "MC_ROLL_P"},
      {"pitch_p", &control::Px4Config::pitch_p, {0.0, 50.0}, "1/s", "MC_PITCH_P"},
      {"yaw_p", &control::Px4Config::yaw_p, {0.0, 50.0}, "1/s", "MC_YAW_P"},
  };
  AddFieldKeys(t, "px4.", [](auto& c) -> auto& { return c.control.px4; }, gains,
               [](const std::string&) { return std::string("px4 cascade gain "); });

  // hover thrust and PX4's hover-thrust estimator
  t->Add(DoubleParam(
      "px4.hover_thrust", [](auto& c) -> auto& { return c.control.px4.hover_thrust; },
      Range{0.0, 1.0, false, true}, "",
      "MPC_THR_HOVER: hover thrust, fraction of the maximum collective thrust; 0: m_B g / "
      "(4 k_f omega_max^2) from the believed vehicle mass (base + arm, no payload), as "
      "identification would set it"));
  t->Add(BoolParam("px4.hover_thrust_estimator",
                   [](auto& c) -> auto& { return c.control.px4.hover_thrust_estimator; },
                   "MPC_USE_HTE: estimate the hover thrust in flight (PX4's hover-thrust "
                   "estimator; false: the thrust law keeps px4.hover_thrust and the vertical "
                   "integrator takes the rest)"));
  static const FieldKey<control::HoverThrustEstimatorConfig> hte[] = {
      {"process_noise", &control::HoverThrustEstimatorConfig::process_noise, {1e-4, 1.0},
       "1/s", "HTE_HT_NOISE: hover-thrust process noise (1 sigma, normalised thrust per s)"},
      {"acc_gate", &control::HoverThrustEstimatorConfig::acc_gate, {1.0, 10.0}, "SD",
       "HTE_ACC_GATE: innovation gate of the vertical acceleration"},
      {"initial_error", &control::HoverThrustEstimatorConfig::initial_error, {0.0, 1.0}, "",
       "HTE_HT_ERR_INIT: initial hover-thrust error (1 sigma, normalised thrust)"},
      {"thrust_range", &control::HoverThrustEstimatorConfig::thrust_range, {0.01, 0.4}, "",
       "HTE_THR_RANGE: the estimate stays within this of the initial hover thrust "
       "(normalised)"},
      {"vxy_threshold", &control::HoverThrustEstimatorConfig::vxy_threshold, {1.0, 20.0},
       "m/s", "HTE_VXY_THR: above this horizontal speed the measurement noise grows"},
      {"vz_threshold", &control::HoverThrustEstimatorConfig::vz_threshold, {1.0, 10.0}, "m/s",
       "HTE_VZ_THR: above this vertical speed the measurement noise grows"},
  };
  AddFieldKeys(t, "px4.hte.", [](auto& c) -> auto& { return c.control.px4.hte; }, hte,
               [](const std::string&) { return std::string("px4 hover-thrust estimator, "); });

  RegisterReferenceMethod(t);

  t->Add(DoubleParam("rate_loop.rate", [](auto& c) -> auto& { return c.control.rate.rate; }, 100.0,
                     1000.0, "Hz", "body-rate loop + mixer rate (divides the physics rate)"));
  t->Add(Vec3Param("rate_loop.p", [](auto& c) -> auto& { return c.control.rate.p; }, 0.0, 10.0,
                   "", "MC_*RATE_P roll,pitch,yaw (PX4-normalised)"));
  t->Add(Vec3Param("rate_loop.i", [](auto& c) -> auto& { return c.control.rate.i; }, 0.0, 10.0,
                   "", "MC_*RATE_I roll,pitch,yaw"));
  t->Add(Vec3Param("rate_loop.d", [](auto& c) -> auto& { return c.control.rate.d; }, 0.0, 1.0,
                   "", "MC_*RATE_D roll,pitch,yaw"));
  t->Add(Vec3Param("rate_loop.ff", [](auto& c) -> auto& { return c.control.rate.ff; }, 0.0, 10.0,
                   "", "MC_*RATE_FF roll,pitch,yaw"));

  t->Add(DoubleParam("arm_control.kp", [](auto& c) -> auto& { return c.control.arm.kp; }, 0.0,
                     100.0, "1/s", "task-space position gain"));
  t->Add(DoubleParam("arm_control.kd", [](auto& c) -> auto& { return c.control.arm.kd; }, 0.0,
                     0.99, "", "task-space velocity-error gain"));
  t->Add(DoubleParam("arm_control.velocity_limit",
                     [](auto& c) -> auto& { return c.control.arm.velocity_limit; }, 0.01, 100.0,
                     "rad/s", "servo velocity command limit"));
}

void RegisterBelief(ParamTable* t) {
  t->Add(BeliefParam("belief.mass", [](auto& c) -> auto& { return c.belief.mass; }, 0.01, 100.0,
                     "kg", "controller's belief of the vehicle mass without payload"));
  t->Add(BeliefParam("belief.payload_mass", [](auto& c) -> auto& { return c.belief.payload_mass; },
                     0.0, 10.0, "kg", "controller's belief of the payload mass"));
  t->Add(DoubleParam("belief.inertia_scale",
                     [](auto& c) -> auto& { return c.belief.inertia_scale; }, 0.1, 10.0, "",
                     "believed inertia / true inertia"));
  t->Add(DoubleParam("belief.k_f_scale", [](auto& c) -> auto& { return c.belief.k_f_scale; }, 0.1,
                     10.0, "", "believed thrust coefficient / true"));
}

void RegisterSensors(ParamTable* t) {
  t->Add(BoolParam("sensors.ideal", [](auto& c) -> auto& { return c.sensors.ideal; },
                   "no noise, bias or quantisation on any sensor (rates and latency kept)"));
  t->Add(DoubleParam("imu.rate", [](auto& c) -> auto& { return c.sensors.imu.rate_hz; }, 1.0,
                     1e5, "Hz", "IMU output rate"));
  t->Add(DoubleParam("imu.accel_noise_density",
                     [](auto& c) -> auto& { return c.sensors.imu.accel_noise_density; }, 0.0, 1.0,
                     "m/s^2/sqrt(Hz)", "accelerometer white noise"));
  t->Add(DoubleParam("imu.gyro_noise_density",
                     [](auto& c) -> auto& { return c.sensors.imu.gyro_noise_density; }, 0.0, 1.0,
                     "rad/s/sqrt(Hz)", "gyro white noise"));
  t->Add(DoubleParam("imu.accel_bias_random_walk",
                     [](auto& c) -> auto& { return c.sensors.imu.accel_bias_random_walk; }, 0.0,
                     1.0, "m/s^3/sqrt(Hz)", "accelerometer bias random walk"));
  t->Add(DoubleParam("imu.gyro_bias_random_walk",
                     [](auto& c) -> auto& { return c.sensors.imu.gyro_bias_random_walk; }, 0.0, 1.0,
                     "rad/s^2/sqrt(Hz)", "gyro bias random walk"));
  t->Add(DoubleParam("imu.accel_bias_initial",
                     [](auto& c) -> auto& { return c.sensors.imu.accel_bias_initial_std; }, 0.0,
                     10.0, "m/s^2", "turn-on accelerometer bias (1 sigma per axis)"));
  t->Add(DoubleParam("imu.gyro_bias_initial",
                     [](auto& c) -> auto& { return c.sensors.imu.gyro_bias_initial_std; }, 0.0, 1.0,
                     "rad/s", "turn-on gyro bias (1 sigma per axis)"));
  t->Add(DoubleParam("mocap.rate", [](auto& c) -> auto& { return c.sensors.mocap.rate_hz; }, 1.0,
                     1e4, "Hz", "motion-capture frame rate"));
  t->Add(DoubleParam("mocap.latency", [](auto& c) -> auto& { return c.sensors.mocap.latency; }, 0.0,
                     1.0, "s", "motion-capture latency"));
  t->Add(DoubleParam("mocap.position_noise",
                     [](auto& c) -> auto& { return c.sensors.mocap.position_noise_std; }, 0.0, 1.0,
                     "m", "position noise (1 sigma per axis)"));
  t->Add(DoubleParam("mocap.attitude_noise",
                     [](auto& c) -> auto& { return c.sensors.mocap.attitude_noise_std; }, 0.0, 1.0,
                     "rad", "attitude noise (1 sigma per axis)"));
  t->Add(DoubleParam("mocap.velocity_cutoff",
                     [](auto& c) -> auto& { return c.sensors.mocap.velocity_cutoff_hz; }, 0.0, 1e3,
                     "Hz", "low-pass on the differenced velocity (0: none)"));
  t->Add(DoubleParam("encoders.rate", [](auto& c) -> auto& { return c.sensors.encoders.rate_hz; },
                     1.0, 1e4, "Hz", "servo encoder read rate"));
  t->Add(BoolParam("encoders.quantise", [](auto& c) -> auto& { return c.sensors.encoders.quantise; },
                   "quantise position and velocity feedback"));
}

void RegisterLimits(ParamTable* t) {
  t->Add(DoubleParam("episode.settle_time",
                     [](auto& c) -> auto& { return c.episode.settle_time; }, 0.0, 1e5, "s",
                     "metrics start at this time"));
  t->Add(DoubleParam("episode.telemetry_rate",
                     [](auto& c) -> auto& { return c.episode.telemetry_rate; }, 1e-3, 1e4, "Hz",
                     "telemetry CSV row rate (divides the physics rate)"));
  t->Add(DoubleParam("episode.max_tilt", [](auto& c) -> auto& { return c.episode.max_tilt; }, 0.01,
                     M_PI, "rad", "tilt past which the episode ends as flipped"));
  t->Add(DoubleParam("episode.max_position_error",
                     [](auto& c) -> auto& { return c.episode.max_position_error; }, 1e-3, 1e4, "m",
                     "base position error past which the episode ends"));
  t->Add(DoubleParam("episode.max_speed", [](auto& c) -> auto& { return c.episode.max_speed; },
                     0.1, 1e3, "m/s", "base speed past which the episode ends as diverged"));
}

}  // namespace

void RegisterFlightParams(ParamTable* table) {
  RegisterController(table);
  RegisterBelief(table);
  RegisterSensors(table);
  RegisterLimits(table);
}

}  // namespace deltabench::bench
