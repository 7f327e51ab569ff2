// Keys of the flight computer: controller choice and gains, the controller's belief of
// the vehicle, sensors, and the episode's termination bounds.

#include <limits>

#include "bench/param_types.h"
#include "bench/scenario_params.h"

namespace deltabench::bench {
namespace {

/// A number or the word "truth" (stored as NaN: the controller is told the true value).
template <typename F>
Param BeliefParam(std::string key, F acc, double lo, double hi, std::string unit,
                  std::string help) {
  Param p = DoubleParam(std::move(key), acc, lo, hi, std::move(unit), std::move(help));
  p.expected = "'truth' or a number in " + RangeText(lo, hi);
  auto number = p.parse;
  p.parse = [acc, number](ScenarioConfig& c, const std::string& s) {
    if (s == "truth") {
      acc(c) = std::nan("");
      return;
    }
    number(c, s);
  };
  p.format = [acc](const ScenarioConfig& c) {
    return std::isnan(acc(c)) ? std::string("truth") : FormatDouble(acc(c));
  };
  return p;
}

void RegisterController(ParamTable* t) {
  t->Add(ChoiceParam<std::string>(
      "controller.name", [](auto& c) -> auto& { return c.controller; },
      [] {
        std::vector<std::pair<std::string, std::string>> names;
        for (const std::string& n : control::ControllerNames()) names.emplace_back(n, n);
        return names;
      }(),
      "built-in controller under test"));
  t->Add(DoubleParam("controller.outer_loop_rate",
                     [](auto& c) -> auto& { return c.control.outer_loop_rate; }, 10.0, 1000.0, "Hz",
                     "position / velocity loop rate"));
  t->Add(BoolParam("controller.airmode", [](auto& c) -> auto& { return c.control.mixer.airmode; },
                   "mixer may raise the collective to keep roll/pitch authority (PX4 airmode)"));

  // PX4 cascade gains (PX4 parameter names in the help)
  struct Gain {
    const char* key;
    double control::Px4Config::*field;
    double lo, hi;
    const char* unit;
    const char* help;
  };
  static const Gain gains[] = {
      {"xy_p", &control::Px4Config::xy_p, 0.0, 50.0, "1/s", "MPC_XY_P"},
      {"z_p", &control::Px4Config::z_p, 0.0, 50.0, "1/s", "MPC_Z_P"},
      {"xy_vel_p", &control::Px4Config::xy_vel_p, 0.0, 50.0, "1/s", "MPC_XY_VEL_P_ACC"},
      {"xy_vel_i", &control::Px4Config::xy_vel_i, 0.0, 50.0, "1/s^2", "MPC_XY_VEL_I_ACC"},
      {"xy_vel_d", &control::Px4Config::xy_vel_d, 0.0, 10.0, "", "MPC_XY_VEL_D_ACC"},
      {"z_vel_p", &control::Px4Config::z_vel_p, 0.0, 50.0, "1/s", "MPC_Z_VEL_P_ACC"},
      {"z_vel_i", &control::Px4Config::z_vel_i, 0.0, 50.0, "1/s^2", "MPC_Z_VEL_I_ACC"},
      {"z_vel_d", &control::Px4Config::z_vel_d, 0.0, 10.0, "", "MPC_Z_VEL_D_ACC"},
      {"xy_vel_max", &control::Px4Config::xy_vel_max, 0.01, 50.0, "m/s", "MPC_XY_VEL_MAX"},
      {"z_vel_max_up", &control::Px4Config::z_vel_max_up, 0.01, 50.0, "m/s", "MPC_Z_VEL_MAX_UP"},
      {"z_vel_max_down", &control::Px4Config::z_vel_max_down, 0.01, 50.0, "m/s",
       "MPC_Z_VEL_MAX_DN"},
      {"tilt_max", &control::Px4Config::tilt_max, 0.05, 1.5, "rad", "MPC_TILTMAX_AIR"},
      {"roll_p", &control::Px4Config::roll_p, 0.0, 50.0, "1/s", "MC_ROLL_P"},
      {"pitch_p", &control::Px4Config::pitch_p, 0.0, 50.0, "1/s", "MC_PITCH_P"},
      {"yaw_p", &control::Px4Config::yaw_p, 0.0, 50.0, "1/s", "MC_YAW_P"},
  };
  for (const Gain& g : gains) {
    const auto field = g.field;
    t->Add(DoubleParam(std::string("px4.") + g.key,
                       [field](auto& c) -> auto& { return c.control.px4.*field; }, g.lo, g.hi,
                       g.unit, std::string("px4 cascade gain ") + g.help));
  }

  t->Add(DoubleParam("rate_loop.rate", [](auto& c) -> auto& { return c.control.rate.rate; }, 250.0,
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
