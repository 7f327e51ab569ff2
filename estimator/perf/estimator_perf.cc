// Time per call of the state estimators on synthetic sensors (1 kHz ticks, the IMU at
// 500 or 400 Hz, motion capture at 100 Hz).
//
//   estimator_perf --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// per_tick is the time per 1 kHz physics tick averaged over 2 s of ticks (the headline
// figure: the bench's budget is well under 0.4 us per tick); per_pose is the mean OnPose
// (delayed filter advanced to the stamp, fusion, re-propagation to the newest sample) and
// per_imu the rest divided by the IMU samples. EkfImuOnly's per_imu is the IMU path alone
// (buffer push and one strapdown step; the horizon is long enough that the delayed
// filter never moves).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <vector>

#include "estimator/estimator_factory.h"
#include "estimator/test/sensor_simulator.h"
#include "estimator/test/truth_trajectory.h"

namespace deltabench::estimator {
namespace {

constexpr double kDuration = 2.0;  // s of inputs per iteration
using Clock = std::chrono::steady_clock;

std::vector<test::SensorTick> Record(double imu_rate_hz, int latency_ticks) {
  static const test::TruthTrajectory truth(test::TrajectoryShape::Moving());
  test::SensorSimConfig sensors;
  sensors.imu_rate_hz = imu_rate_hz;
  sensors.mocap_latency_ticks = latency_ticks;
  test::SensorSimulator sim(truth, sensors, 1);
  std::vector<test::SensorTick> ticks;
  ticks.reserve(static_cast<std::size_t>(kDuration / sensors.physics_dt));
  for (int k = 0; k < static_cast<int>(kDuration / sensors.physics_dt); ++k) {
    ticks.push_back(sim.Step());
  }
  return ticks;
}

// args: IMU rate [Hz], pose latency [ms]
void Tick(benchmark::State& state, const char* type) {
  const auto imu_rate = static_cast<double>(state.range(0));
  const auto latency_ms = static_cast<int>(state.range(1));
  const std::vector<test::SensorTick> ticks = Record(imu_rate, latency_ms);
  EstimatorConfig config;
  config.imu_rate_hz = imu_rate;
  config.pose_latency = 1e-3 * latency_ms;
  const auto estimator = MakeStateEstimator(type, config);
  std::int64_t poses = 0;
  std::int64_t imus = 0;
  for (const test::SensorTick& tick : ticks) {
    poses += tick.has_pose;
    imus += tick.has_imu;
  }
  // the OnPose calls timed apart (the clock reads add ~20-40 ns to each)
  double pose_seconds = 0.0;
  double all_seconds = 0.0;
  for (auto _ : state) {
    const auto begin = Clock::now();
    estimator->Reset();
    for (const test::SensorTick& tick : ticks) {
      if (tick.has_imu) {
        estimator->OnImu(tick.imu);
      }
      if (tick.has_pose) {
        const auto pose_begin = Clock::now();
        estimator->OnPose(tick.pose);
        pose_seconds += std::chrono::duration<double>(Clock::now() - pose_begin).count();
      }
    }
    benchmark::DoNotOptimize(estimator->Estimate());
    all_seconds += std::chrono::duration<double>(Clock::now() - begin).count();
  }
  const auto iterations = static_cast<double>(state.iterations());
  state.counters["per_tick"] = benchmark::Counter(
      static_cast<double>(ticks.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["per_pose"] = pose_seconds / (iterations * static_cast<double>(poses));
  state.counters["per_imu"] =
      (all_seconds - pose_seconds) / (iterations * static_cast<double>(imus));
}

void EkfTick(benchmark::State& state) { Tick(state, "ekf"); }
void ComplementaryTick(benchmark::State& state) { Tick(state, "complementary"); }
void RawTick(benchmark::State& state) { Tick(state, "raw"); }

BENCHMARK(EkfTick)->Args({500, 10})->Args({500, 30})->Args({500, 50})->Args({400, 10});
BENCHMARK(ComplementaryTick)->Args({500, 10})->Args({500, 50});
BENCHMARK(RawTick)->Args({500, 10});

void EkfImuOnly(benchmark::State& state) {
  const std::vector<test::SensorTick> ticks = Record(500.0, 10);
  EstimatorConfig config;
  config.imu_rate_hz = 500.0;
  config.fusion_horizon = 1.0;
  const auto estimator = MakeStateEstimator("ekf", config);
  // the first pose (stamp 0) right after the first IMU sample, then 0.9 s of IMU only
  PoseInput first_pose;
  for (const test::SensorTick& tick : ticks) {
    if (tick.has_pose) {
      first_pose = tick.pose;
      break;
    }
  }
  std::vector<ImuInput> imu;
  for (const test::SensorTick& tick : ticks) {
    if (tick.has_imu && tick.t < 0.9) {
      imu.push_back(tick.imu);
    }
  }
  for (auto _ : state) {
    estimator->Reset();
    estimator->OnImu(imu.front());
    estimator->OnPose(first_pose);
    for (std::size_t i = 1; i < imu.size(); ++i) {
      estimator->OnImu(imu[i]);
    }
    benchmark::DoNotOptimize(estimator->Estimate());
  }
  state.counters["per_imu"] = benchmark::Counter(
      static_cast<double>(imu.size() - 1),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(EkfImuOnly);

}  // namespace
}  // namespace deltabench::estimator

BENCHMARK_MAIN();
