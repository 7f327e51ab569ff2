// Cost of a whole episode (physics + sensors + controller + rate loop + mixer + metrics,
// no telemetry file) against the bare physics step of the same model, in one run.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>

#include "bench/episode.h"
#include "bench/scenario.h"
#include "physics/aerial_manipulator.h"
#include "physics/sensors.h"

namespace deltabench::bench {
namespace {

using Clock = std::chrono::steady_clock;

// Bare physics: the same vehicle and payload, servos driven, no controller; [s per tick]
double BarePhysicsSecondsPerTick(const ScenarioConfig& config, std::int64_t ticks,
                                 bool with_sensors) {
  physics::VehicleConfig v = config.vehicle;
  v.world.ground = false;
  physics::AerialManipulator sim(v, nullptr);
  physics::SensorSuite sensors(config.sensors, v.world.dt, 1);
  sim.SetMotorSpeeds(Eigen::Vector4d::Constant(sim.HoverOmega()));
  const double w = 2.0 * M_PI * 0.5;
  const auto start = Clock::now();
  for (std::int64_t k = 0; k < ticks; ++k) {
    const double t = sim.state().t;
    sim.SetServoVelocityCommands(0.1 * w * Eigen::Vector3d(std::cos(w * t), std::cos(w * t + 2.1),
                                                           std::cos(w * t + 4.2)));
    sim.Step();
    if (with_sensors) sensors.Sample(sim.state());
  }
  return std::chrono::duration<double>(Clock::now() - start).count() / static_cast<double>(ticks);
}

// The hover scenario of experiment 1 (px4, 0.2 kg, arm moving), 10 s per episode.
void BM_Episode(benchmark::State& state) {
  ScenarioConfig config =
      LoadScenario("configs/hover_arm_payload.ini", {"episode.duration=10"});
  const double dt = config.vehicle.world.dt;
  const auto ticks = static_cast<std::int64_t>(std::llround(config.episode.duration / dt));
  double episode_s = 0.0;
  std::int64_t episodes = 0;
  for (auto _ : state) {
    const auto start = Clock::now();
    const EpisodeResult r = RunEpisode(config);
    episode_s += std::chrono::duration<double>(Clock::now() - start).count();
    ++episodes;
    benchmark::DoNotOptimize(r.metrics.base_rmse);
  }
  const double per_tick = episode_s / static_cast<double>(episodes * ticks);
  const double physics = BarePhysicsSecondsPerTick(config, 2000, false);
  const double with_sensors = BarePhysicsSecondsPerTick(config, 2000, true);
  state.counters["episode_us_per_tick"] = per_tick * 1e6;
  state.counters["physics_us_per_step"] = physics * 1e6;
  state.counters["physics_sensors_us_per_step"] = with_sensors * 1e6;
  state.counters["non_physics_overhead"] = (per_tick - physics) / per_tick;
  state.counters["realtime_factor"] = dt / per_tick;
}
BENCHMARK(BM_Episode)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace deltabench::bench
