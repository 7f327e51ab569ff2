// The constraint solvers (world.solver, world.solver_factor) against each other in one run:
// the full model's episode and its bare physics step, the vehicle alone, alternated round
// by round, medians over the rounds.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/perf/perf_support.h"
#include "bench/scenario/scenario.h"
#include "physics/aerial_manipulator.h"

namespace deltabench::bench {
namespace {

using perf::Median;
using perf::ThreadSeconds;

// CPU s of one episode; its closure error and base RMSE
double Episode(const ScenarioConfig& config, double* closure, double* rmse) {
  const double start = ThreadSeconds();
  const EpisodeResult result = RunEpisode(config, {});
  const double s = ThreadSeconds() - start;
  if (result.status != EpisodeStatus::kOk) {
    std::fprintf(stderr, "deltabench_perf: the timed episode ended early (%s: %s)\n",
                 StatusName(result.status).c_str(), result.reason.c_str());
    std::exit(1);
  }
  *closure = std::max(*closure, result.metrics.closure_error_max);
  *rmse = result.metrics.base_rmse;
  return s;
}

// CPU s per AerialManipulator::Step of the scenario's model in still air, servos swinging,
// rotors at hover speed, no ground (as PhysicsSecondsPerTick in episode_perf.cc)
double Physics(const ScenarioConfig& config, std::int64_t ticks) {
  physics::VehicleConfig vehicle = config.vehicle;
  vehicle.world.ground = false;
  physics::AerialManipulator sim(vehicle, nullptr);
  sim.SetMotorSpeeds(Eigen::Vector4d::Constant(sim.HoverOmega()));
  const double w = 2.0 * M_PI * 0.5;
  const double start = ThreadSeconds();
  for (std::int64_t k = 0; k < ticks; ++k) {
    const double t = sim.state().t;
    sim.SetServoVelocityCommands(
        0.1 * w * Eigen::Vector3d(std::cos(w * t), std::cos(w * t + 2.1), std::cos(w * t + 4.2)));
    sim.Step();
  }
  return (ThreadSeconds() - start) / static_cast<double>(ticks);
}

// Figure 1 and 2 of docs/performance.md (full model: arm, 0.2 kg payload, Dryden wind,
// sensors, EKF, ndob_hpf, dc_motor servo, 1 kHz, 10 s) and figure 3 (vehicle only, 240 Hz,
// px4) for each solver, the solvers alternated within every round.
void BM_Solvers(benchmark::State& state) {
  constexpr int kRounds = 7;
  const std::string file = "configs/hover_arm_payload.ini";
  const std::vector<std::string> full_keys = {"episode.duration=10", "controller.name=ndob_hpf",
                                              "wind.speed=3", "wind.turbulence=light",
                                              "wind.turbulence_model=dryden"};
  const std::vector<std::string> quad_keys = {"episode.duration=10",
                                              "controller.name=px4",
                                              "arm.enabled=false",
                                              "payload.mass=0",
                                              "world.dt=0.004166666666666667",
                                              "controller.outer_loop_rate=48",
                                              "rate_loop.rate=240",
                                              "imu.rate=240",
                                              "mocap.rate=48",
                                              "bus.rate=48"};
  const std::vector<std::string> solvers = {"world.solver=mlcp",
                                            "world.solver=structured world.solver_factor=block",
                                            "world.solver=structured world.solver_factor=dense",
                                            "world.solver=structured world.solver_factor=graph",
                                            "world.solver=structured world.solver_factor=amd"};
  const std::vector<std::string> names = {"mlcp", "structured/block", "structured/dense",
                                          "structured/graph", "structured/amd"};
  std::vector<ScenarioConfig> full, quad;
  for (const std::string& s : solvers) {
    std::vector<std::string> f = full_keys;
    std::vector<std::string> q = quad_keys;
    std::size_t begin = 0;
    while (begin < s.size()) {
      const std::size_t end = std::min(s.find(' ', begin), s.size());
      f.push_back(s.substr(begin, end - begin));
      q.push_back(s.substr(begin, end - begin));
      begin = end + 1;
    }
    full.push_back(LoadScenario(file, f));
    quad.push_back(LoadScenario(file, q));
  }
  const double dt = full[0].vehicle.world.dt;
  const auto ticks = static_cast<std::int64_t>(std::llround(full[0].episode.duration / dt));
  const double quad_dt = quad[0].vehicle.world.dt;
  const auto quad_ticks = static_cast<double>(std::llround(quad[0].episode.duration / quad_dt));
  const std::size_t n = solvers.size();
  for (auto _ : state) {
    std::vector<std::vector<double>> tick(n), physics(n), ratio(n), quad_tick(n);
    std::vector<double> closure(n, 0.0), rmse(n, 0.0);
    double unused = 0.0;
    for (int r = 0; r < kRounds; ++r) {
      for (std::size_t s = 0; s < n; ++s) {
        const double f = Episode(full[s], &closure[s], &rmse[s]) / static_cast<double>(ticks);
        const double p = Physics(full[s], ticks);
        const double q = Episode(quad[s], &unused, &unused) / quad_ticks;
        tick[s].push_back(f);
        physics[s].push_back(p);
        ratio[s].push_back(f / p);
        quad_tick[s].push_back(q);
      }
    }
    std::printf("solvers (CPU time, medians of %d alternated rounds):\n", kRounds);
    std::printf("  %-18s %10s %8s %10s %8s %12s %12s %10s\n", "solver", "us/tick", "rtf",
                "physics us", "all-in/p", "closure mm", "base rmse m", "quad rtf");
    for (std::size_t s = 0; s < n; ++s) {
      const double t = Median(tick[s]);
      std::printf("  %-18s %10.2f %7.1fx %10.2f %8.3f %12.6f %12.9f %9.0fx\n", names[s].c_str(),
                  t * 1e6, dt / t, Median(physics[s]) * 1e6, Median(ratio[s]), closure[s] * 1e3,
                  rmse[s], quad_dt / Median(quad_tick[s]));
      state.counters[names[s] + "_rtf"] = dt / t;
    }
  }
}
BENCHMARK(BM_Solvers)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace deltabench::bench
