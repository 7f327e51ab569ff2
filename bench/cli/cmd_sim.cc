// deltabench sim: a passive simulation of the configured vehicle (no controller):
// rotors held at the analytic hover speed, servos holding their angles.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <string>
#include <system_error>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/scenario/scenario.h"
#include "physics/aerial_manipulator.h"

namespace deltabench::bench {
namespace {

struct PassiveResult {
  double drift{0.0};         // m, base displacement at the end
  double max_closure{0.0};   // m
  double max_tilt{0.0};      // rad
  double thrust_error{0.0};  // relative, total thrust vs total weight at the end
  long fallbacks{0};
  double wall_s{0.0};
  long ticks{0};
};

PassiveResult RunPassive(const ScenarioConfig& config) {
  physics::AerialManipulator sim(config.vehicle, nullptr);
  const double w = sim.HoverOmega();
  sim.SetMotorSpeeds(Eigen::Vector4d::Constant(w));
  sim.SetServoVelocityCommands(Eigen::Vector3d::Zero());
  const Eigen::Vector3d p0 = sim.state().p_WB;
  const long ticks = std::lround(config.episode.duration / config.vehicle.world.dt);
  PassiveResult r;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < ticks; ++k) {
    sim.Step();
    r.max_closure = std::max(r.max_closure, sim.state().closure_error);
    r.max_tilt = std::max(r.max_tilt, sim.state().platform_tilt);
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.ticks = ticks;
  r.drift = (sim.state().p_WB - p0).norm();
  const double weight = sim.TotalMass() * config.vehicle.world.gravity;
  r.thrust_error = sim.state().rotor_thrust.sum() / weight - 1.0;
  r.fallbacks = sim.solver_fallbacks();
  return r;
}

void PrintPassive(std::ostream& out, const ScenarioConfig& config, const PassiveResult& r) {
  char line[256];
  std::snprintf(line, sizeof line,
                "passive hover, %.2f s at dt = %.4f s (%ld ticks)\n"
                "  base drift        %.3f mm\n"
                "  thrust / weight   %+.4f %%\n"
                "  loop closure max  %.2e m\n"
                "  platform tilt max %.2e rad\n"
                "  solver fallbacks  %ld\n"
                "  wall time         %.3f s (%.1f us/step, %.0fx real time)\n",
                config.episode.duration, config.vehicle.world.dt, r.ticks, r.drift * 1e3,
                r.thrust_error * 100.0, r.max_closure, r.max_tilt, r.fallbacks, r.wall_s,
                1e6 * r.wall_s / static_cast<double>(std::max(1L, r.ticks)),
                config.episode.duration / std::max(r.wall_s, 1e-9));
  out << line;
}

}  // namespace

int SimCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& /*err*/) {
  CommandLine cl("sim");
  std::string config_path;
  std::vector<std::string> sets;
  double duration = 1.0;
  cl.options().add_options()("config", po::value(&config_path), "scenario file")(
      "duration", po::value(&duration)->default_value(1.0), "simulated time [s]")(
      "set", po::value(&sets)->composing(), "override a key: --set payload.mass=0.2");
  cl.positional().add("config", 1);
  if (!cl.Parse(
          args, out, "sim [CONFIG] [--duration S] [--set key=value ...]",
          "Passive simulation with no controller: rotors at the analytic hover speed, servos\n"
          "holding. Prints the base drift, thrust balance, loop-closure error and speed."))
    return kExitOk;
  if (!(duration > 0.0 && duration <= 3600.0)) {
    throw InputError("deltabench sim --duration " + std::to_string(duration) +
                     ": expected a number in (0, 3600] s");
  }
  ScenarioConfig config = LoadScenario(config_path, sets);
  config.episode.duration = duration;
  PrintPassive(out, config, RunPassive(config));
  return kExitOk;
}

}  // namespace deltabench::bench
