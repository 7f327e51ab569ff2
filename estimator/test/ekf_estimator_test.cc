#include "estimator/ekf_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <utility>
#include <vector>

#include "estimator/error_covariance.h"
#include "estimator/estimator_factory.h"
#include "estimator/nav_state.h"
#include "estimator/test/sensor_simulator.h"
#include "estimator/test/truth_trajectory.h"

// Heap allocations of this test executable, counted to show that the estimators allocate
// nothing after construction. Not inlined, so that the compiler pairs every delete with
// this new (inlined, GCC 12 takes the free() for a mismatch of the library's new).
namespace {
std::int64_t g_allocations = 0;
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace deltabench::estimator::test {
namespace {

constexpr double kDt = 0.001;  // s, the bench's physics tick

EstimatorConfig FilterConfig(const SensorSimConfig& sensors) {
  EstimatorConfig config;
  config.imu_rate_hz = sensors.imu_rate_hz;
  config.pose_rate_hz = 1.0 / (sensors.mocap_period_ticks * sensors.physics_dt);
  config.pose_latency = sensors.mocap_latency_ticks * sensors.physics_dt;
  return config;
}

// Feeds the sensors to the estimator tick by tick (IMU before pose, as the bench samples),
// calling `per_tick(tick, sim)` after each.
template <typename PerTick>
void Feed(StateEstimator* estimator, SensorSimulator* sim, double duration, PerTick per_tick) {
  const auto ticks = static_cast<std::int64_t>(std::llround(duration / kDt));
  for (std::int64_t k = 0; k <= ticks; ++k) {
    const SensorTick& tick = sim->Step();
    if (tick.has_imu) {
      estimator->OnImu(tick.imu);
    }
    if (tick.has_pose) {
      estimator->OnPose(tick.pose);
    }
    per_tick(tick, *sim);
  }
}

double Nees(const Eigen::Vector3d& error, const Eigen::Matrix3d& P) {
  return error.dot(P.ldlt().solve(error));
}

// one bias (accelerometer or gyro) over the seeded runs: the sums of the squared initial
// bias, of the squared error at the end and of its NEES there, the worst error at the end
struct BiasTally {
  double initial_sq{0.0};
  double end_sq{0.0};
  double end_nees{0.0};
  double end_worst{0.0};

  void AddEnd(const Eigen::Vector3d& error, const Eigen::Matrix3d& P) {
    const double e = error.norm();
    end_nees += Nees(error, P);
    end_sq += e * e;
    end_worst = std::max(end_worst, e);
  }
};

// ---------------------------------------------------------------------------------------
// consistency: NEES of position and velocity over seeded runs, biases

TEST(EkfEstimatorTest, ConsistentOverFiftyRunsAndBiasesConverge) {
  constexpr int kRuns = 50;
  constexpr double kDuration = 8.0;
  const TruthTrajectory truth(TrajectoryShape::Moving());
  const SensorSimConfig sensors;
  const EstimatorConfig config = FilterConfig(sensors);
  // check instants: pose stamps every 0.5 s from 1 s
  std::vector<double> check_times;
  for (double t = 1.0; t <= kDuration - 0.05; t += 0.5) {
    check_times.push_back(t);
  }
  std::vector<double> nees_p(check_times.size(), 0.0);
  std::vector<double> nees_v(check_times.size(), 0.0);
  std::vector<int> counts(check_times.size(), 0);
  BiasTally accel_bias;
  BiasTally gyro_bias;
  for (int run = 0; run < kRuns; ++run) {
    EkfEstimator ekf(config);
    SensorSimulator sim(truth, sensors, 1000 + static_cast<std::uint64_t>(run));
    bool first = true;
    Feed(&ekf, &sim, kDuration, [&](const SensorTick& tick, const SensorSimulator& s) {
      if (first && tick.has_imu) {
        accel_bias.initial_sq += s.accel_bias().squaredNorm();
        gyro_bias.initial_sq += s.gyro_bias().squaredNorm();
        first = false;
      }
      if (!tick.has_pose) {
        return;
      }
      for (std::size_t i = 0; i < check_times.size(); ++i) {
        if (std::abs(tick.pose.stamp - check_times[i]) > 1e-9) {
          continue;
        }
        const StateEstimate delayed = ekf.DelayedEstimate();
        ASSERT_NEAR(delayed.stamp, tick.pose.stamp, 1e-12);
        const TruthSample at = truth.At(tick.pose.stamp);
        const auto& P = ekf.covariance();
        nees_p[i] += Nees(delayed.p_WB - at.p_WB, P.block<3, 3>(0, 0));
        nees_v[i] += Nees(delayed.v_WB - at.v_WB, P.block<3, 3>(3, 3));
        ++counts[i];
      }
    });
    if (run == 0) {
      const auto sigma = ekf.Estimate().covariance_diag.cwiseSqrt();
      std::cout << "filter sigma at the end, run 0: accel bias " << sigma.segment<3>(12).transpose()
                << " m/s^2, gyro bias " << sigma.segment<3>(9).transpose() << " rad/s\n";
    }
    // biases at the end (the simulated biases random-walk: compare with the current ones)
    const auto& P_end = ekf.covariance();
    accel_bias.AddEnd(ekf.Estimate().accel_bias_B - sim.accel_bias(), P_end.block<3, 3>(12, 12));
    gyro_bias.AddEnd(ekf.Estimate().gyro_bias_B - sim.gyro_bias(), P_end.block<3, 3>(9, 9));
  }
  const boost::math::chi_squared chi2(3.0 * kRuns);
  const double lower = boost::math::quantile(chi2, 0.025) / kRuns;
  const double upper = boost::math::quantile(chi2, 0.975) / kRuns;
  std::cout << "ANEES 95% band for " << kRuns << " runs, 3 dof: [" << lower << ", " << upper
            << "]\n";
  int inside_p = 0;
  int inside_v = 0;
  double mean_p = 0.0;
  double mean_v = 0.0;
  for (std::size_t i = 0; i < check_times.size(); ++i) {
    ASSERT_EQ(counts[i], kRuns) << check_times[i];
    const double anees_p = nees_p[i] / kRuns;
    const double anees_v = nees_v[i] / kRuns;
    std::cout << "t " << check_times[i] << " s: ANEES position " << anees_p << ", velocity "
              << anees_v << "\n";
    inside_p += anees_p >= lower && anees_p <= upper;
    inside_v += anees_v >= lower && anees_v <= upper;
    mean_p += anees_p / static_cast<double>(check_times.size());
    mean_v += anees_v / static_cast<double>(check_times.size());
  }
  const double accel_bias_rms = std::sqrt(accel_bias.end_sq / kRuns);
  const double gyro_bias_rms = std::sqrt(gyro_bias.end_sq / kRuns);
  std::cout << "inside the band: position " << inside_p << " / " << check_times.size()
            << ", velocity " << inside_v << " / " << check_times.size() << "; mean ANEES position "
            << mean_p << ", velocity " << mean_v << "\n";
  std::cout << "bias error at " << kDuration << " s (norm over 3 axes): accel RMS "
            << accel_bias_rms << " m/s^2 (worst " << accel_bias.end_worst << ", initial RMS "
            << std::sqrt(accel_bias.initial_sq / kRuns) << "), gyro RMS " << gyro_bias_rms
            << " rad/s (worst " << gyro_bias.end_worst << ", initial RMS "
            << std::sqrt(gyro_bias.initial_sq / kRuns) << ")\n";
  std::cout << "bias ANEES at " << kDuration << " s: accel " << accel_bias.end_nees / kRuns
            << ", gyro " << gyro_bias.end_nees / kRuns << "\n";
  RecordProperty("anees_position_mean", std::to_string(mean_p));
  RecordProperty("anees_velocity_mean", std::to_string(mean_v));
  // 95 % bands: most instants inside, the time-averaged ANEES inside
  const auto n = static_cast<int>(check_times.size());
  EXPECT_GE(inside_p, n - 2);
  EXPECT_GE(inside_v, n - 2);
  EXPECT_GT(mean_p, lower);
  EXPECT_LT(mean_p, upper);
  EXPECT_GT(mean_v, lower);
  EXPECT_LT(mean_v, upper);
  // the bias errors are what the filter claims (one instant: the 95 % band)
  EXPECT_GT(accel_bias.end_nees / kRuns, lower);
  EXPECT_LT(accel_bias.end_nees / kRuns, upper);
  EXPECT_GT(gyro_bias.end_nees / kRuns, lower);
  EXPECT_LT(gyro_bias.end_nees / kRuns, upper);
  EXPECT_LT(accel_bias_rms, 3e-3);
  EXPECT_LT(accel_bias.end_worst, 6e-3);
  EXPECT_LT(gyro_bias_rms, 3e-4);
  EXPECT_LT(gyro_bias.end_worst, 6e-4);
}

// ---------------------------------------------------------------------------------------
// delay compensation

struct DelayFigures {
  double ekf_rms{0.0};  // m, estimate of the current position vs truth
  double raw_rms{0.0};  // m, newest pose as it arrived vs truth
};

DelayFigures MeasureDelay(int latency_ticks, std::uint64_t seed, double imu_rate_hz = 500.0) {
  const TruthTrajectory truth(TrajectoryShape::Moving());
  SensorSimConfig sensors;
  sensors.mocap_latency_ticks = latency_ticks;
  sensors.imu_rate_hz = imu_rate_hz;
  EkfEstimator ekf(FilterConfig(sensors));
  const auto raw = MakeStateEstimator("raw", FilterConfig(sensors));
  SensorSimulator sim(truth, sensors, seed);
  double ekf_sq = 0.0;
  double raw_sq = 0.0;
  int n = 0;
  Feed(&ekf, &sim, 8.0, [&](const SensorTick& tick, const SensorSimulator& s) {
    if (tick.has_pose) {
      raw->OnPose(tick.pose);
    }
    // at the IMU ticks, where the estimate is of now (between samples it is held: at
    // 500 Hz and 1.5 m/s that adds ~1 mm RMS over all ticks)
    if (tick.t < 2.0 || !tick.has_imu) {
      return;
    }
    ekf_sq += (ekf.Estimate().p_WB - s.truth().p_WB).squaredNorm();
    raw_sq += (raw->Estimate().p_WB - s.truth().p_WB).squaredNorm();
    ++n;
  });
  return {std::sqrt(ekf_sq / n), std::sqrt(raw_sq / n)};
}

TEST(EkfEstimatorTest, CompensatesTheMocapLatency) {
  const DelayFigures at10 = MeasureDelay(10, 7);
  const DelayFigures at30 = MeasureDelay(30, 7);
  const DelayFigures at50 = MeasureDelay(50, 7);
  for (const auto& [ms, f] :
       std::vector<std::pair<int, DelayFigures>>{{10, at10}, {30, at30}, {50, at50}}) {
    std::cout << "latency " << ms << " ms: RMS error of the current position, ekf "
              << f.ekf_rms * 1e3 << " mm, raw " << f.raw_rms * 1e3 << " mm, ratio "
              << f.raw_rms / f.ekf_rms << "\n";
  }
  // the IMU at 400 Hz, on its 3-2-3-2 tick schedule
  const DelayFigures at30_400hz = MeasureDelay(30, 7, 400.0);
  std::cout << "latency 30 ms, IMU 400 Hz: ekf " << at30_400hz.ekf_rms * 1e3 << " mm, raw "
            << at30_400hz.raw_rms * 1e3 << " mm\n";
  RecordProperty("ratio_raw_ekf_50ms", std::to_string(at50.raw_rms / at50.ekf_rms));
  for (const DelayFigures& f : {at10, at30, at50, at30_400hz}) {
    EXPECT_LT(f.ekf_rms, 0.5e-3);
  }
  // the raw error grows with the latency (about v * (latency + 5 ms)), the filter's hardly
  EXPECT_GT(at50.raw_rms, 3.0 * at10.raw_rms);
  EXPECT_LT(at50.ekf_rms, 1.5 * at10.ekf_rms);
  // measured ~317
  EXPECT_GT(at50.raw_rms / at50.ekf_rms, 150.0);
}

// ---------------------------------------------------------------------------------------
// drop-out

TEST(EkfEstimatorTest, CoastsThroughHalfASecondWithoutPoses) {
  const TruthTrajectory truth(TrajectoryShape::Moving());
  SensorSimConfig sensors;
  sensors.dropout_begin = 5.0;
  sensors.dropout_end = 5.5;                    // poses stamped in [5, 5.5) never arrive
  const double gap_last_arrival = 4.99 + 0.01;  // the last pose before the gap arrives
  const double gap_first_arrival = 5.5 + 0.01;  // the first pose after it
  constexpr double kRecovered = 0.5e-3;         // m
  double worst_gap_error = 0.0;
  double worst_recovery_time = 0.0;
  double worst_before = 0.0;
  double min_growth = 1e300;
  double max_shrink = 0.0;
  for (std::uint64_t seed = 21; seed < 31; ++seed) {
    EkfEstimator ekf(FilterConfig(sensors));
    SensorSimulator sim(truth, sensors, seed);
    double before_sq = 0.0;
    int before_n = 0;
    double gap_error = 0.0;
    double var_before = 0.0;
    double var_gap_end = 0.0;
    double var_after = 0.0;
    double recovered_at = -1.0;
    Feed(&ekf, &sim, 7.0, [&](const SensorTick& tick, const SensorSimulator& s) {
      if (!tick.has_imu) {
        return;  // at the IMU ticks, where the estimate is of now
      }
      const double error = (ekf.Estimate().p_WB - s.truth().p_WB).norm();
      const double var = ekf.Estimate().covariance_diag.head<3>().sum();
      if (tick.t >= 4.0 && tick.t < gap_last_arrival) {
        before_sq += error * error;
        ++before_n;
        var_before = std::max(var_before, var);
      }
      if (tick.t >= gap_last_arrival && tick.t < gap_first_arrival) {
        gap_error = std::max(gap_error, error);
        var_gap_end = var;
      }
      if (tick.t >= gap_first_arrival + 0.2 && tick.t < gap_first_arrival + 0.3) {
        var_after = std::max(var_after, var);
      }
      // recovered: from here to the end within 0.5 mm (about twice the RMS before)
      if (tick.t >= gap_first_arrival) {
        if (error > kRecovered) {
          recovered_at = -1.0;
        } else if (recovered_at < 0.0) {
          recovered_at = tick.t;
        }
      }
    });
    ASSERT_GT(recovered_at, 0.0) << seed;
    const double before_rms = std::sqrt(before_sq / before_n);
    worst_before = std::max(worst_before, before_rms);
    worst_gap_error = std::max(worst_gap_error, gap_error);
    worst_recovery_time = std::max(worst_recovery_time, recovered_at - gap_first_arrival);
    min_growth = std::min(min_growth, var_gap_end / var_before);
    max_shrink = std::max(max_shrink, var_after / var_gap_end);
  }
  std::cout << "drop-out 0.5 s, 10 seeds: RMS error before " << worst_before * 1e3
            << " mm (worst seed), worst error in the gap " << worst_gap_error * 1e3
            << " mm, recovery below 0.5 mm within " << worst_recovery_time * 1e3
            << " ms of the first pose; position variance grew x" << min_growth
            << " (least), fell back to x" << max_shrink << " of the gap's end (most)\n";
  EXPECT_LT(worst_before, 0.4e-3);
  EXPECT_LT(worst_gap_error, 5e-3);
  EXPECT_LT(worst_recovery_time, 0.1);
  EXPECT_GT(min_growth, 10.0);
  EXPECT_LT(max_shrink, 0.1);
}

// ---------------------------------------------------------------------------------------
// determinism, reset, allocation

std::vector<double> Flatten(const StateEstimate& e) {
  std::vector<double> v{e.stamp};
  v.insert(v.end(), e.p_WB.data(), e.p_WB.data() + 3);
  v.insert(v.end(), e.v_WB.data(), e.v_WB.data() + 3);
  v.insert(v.end(), e.q_WB.coeffs().data(), e.q_WB.coeffs().data() + 4);
  v.insert(v.end(), e.omega_B.data(), e.omega_B.data() + 3);
  v.insert(v.end(), e.accel_bias_B.data(), e.accel_bias_B.data() + 3);
  v.insert(v.end(), e.gyro_bias_B.data(), e.gyro_bias_B.data() + 3);
  v.insert(v.end(), e.covariance_diag.data(), e.covariance_diag.data() + 15);
  v.push_back(e.valid ? 1.0 : 0.0);
  return v;
}

std::vector<double> Trace(StateEstimator* estimator, std::uint64_t seed) {
  const TruthTrajectory truth(TrajectoryShape::Moving());
  SensorSimConfig sensors;
  sensors.mocap_latency_ticks = 30;
  SensorSimulator sim(truth, sensors, seed);
  std::vector<double> trace;
  Feed(estimator, &sim, 2.0, [&](const SensorTick&, const SensorSimulator&) {
    const std::vector<double> row = Flatten(estimator->Estimate());
    trace.insert(trace.end(), row.begin(), row.end());
  });
  return trace;
}

TEST(EkfEstimatorTest, SameInputsSameBitsAndResetRestores) {
  for (const char* type : {"ekf", "complementary", "raw"}) {
    EstimatorConfig config;
    config.imu_rate_hz = 500.0;
    config.pose_latency = 0.03;
    const auto a = MakeStateEstimator(type, config);
    const auto b = MakeStateEstimator(type, config);
    const std::vector<double> first = Trace(a.get(), 5);
    const std::vector<double> second = Trace(b.get(), 5);
    a->Reset();
    const std::vector<double> after_reset = Trace(a.get(), 5);
    ASSERT_EQ(first.size(), second.size());
    ASSERT_EQ(first.size(), after_reset.size());
    EXPECT_EQ(std::memcmp(first.data(), second.data(), first.size() * sizeof(double)), 0) << type;
    EXPECT_EQ(std::memcmp(first.data(), after_reset.data(), first.size() * sizeof(double)), 0)
        << type;
    // and a different seed gives different numbers (the comparison can fail)
    const auto c = MakeStateEstimator(type, config);
    const std::vector<double> other = Trace(c.get(), 6);
    EXPECT_NE(std::memcmp(first.data(), other.data(), first.size() * sizeof(double)), 0) << type;
  }
}

TEST(EkfEstimatorTest, AllocatesNothingAfterConstruction) {
  const TruthTrajectory truth(TrajectoryShape::Moving());
  SensorSimConfig sensors;
  sensors.dropout_begin = 1.0;  // the coasting path as well
  sensors.dropout_end = 1.5;
  // the inputs, recorded first (the recording allocates)
  std::vector<SensorTick> ticks;
  ticks.reserve(3000);
  SensorSimulator sim(truth, sensors, 3);
  for (int k = 0; k < 3000; ++k) {
    ticks.push_back(sim.Step());
  }
  for (const char* type : {"ekf", "complementary", "raw"}) {
    const auto estimator = MakeStateEstimator(type, FilterConfig(sensors));
    const std::int64_t before = g_allocations;
    for (const SensorTick& tick : ticks) {
      if (tick.has_imu) {
        estimator->OnImu(tick.imu);
      }
      if (tick.has_pose) {
        estimator->OnPose(tick.pose);
      }
    }
    estimator->Reset();
    const std::int64_t during = g_allocations - before;
    EXPECT_EQ(during, 0) << type;
    EXPECT_TRUE(estimator->Estimate().stamp < 0.0);
  }
  // the counter counts: constructing allocates
  const std::int64_t before = g_allocations;
  const auto estimator = MakeStateEstimator("ekf", EstimatorConfig());
  EXPECT_GT(g_allocations, before);
}

// ---------------------------------------------------------------------------------------
// edges

TEST(EkfEstimatorTest, InvalidUntilTheFirstPoseThenInitialisedFromIt) {
  const TruthTrajectory truth(TrajectoryShape::Moving());
  SensorSimConfig sensors;
  EkfEstimator ekf(FilterConfig(sensors));
  SensorSimulator sim(truth, sensors, 9);
  bool checked = false;
  Feed(&ekf, &sim, 0.05, [&](const SensorTick& tick, const SensorSimulator&) {
    if (tick.t < 0.01 - 1e-9) {
      ASSERT_FALSE(ekf.Estimate().valid) << tick.t;
      if (tick.has_imu) {
        // the raw gyro passes through
        EXPECT_EQ(ekf.Estimate().omega_B, tick.imu.omega_B);
      }
    }
    if (tick.has_pose && !checked) {
      checked = true;
      ASSERT_TRUE(ekf.Estimate().valid);
      const StateEstimate delayed = ekf.DelayedEstimate();
      EXPECT_EQ(delayed.stamp, tick.pose.stamp);
      EXPECT_EQ(delayed.p_WB, tick.pose.p_WB);
      EXPECT_EQ(delayed.v_WB, Eigen::Vector3d::Zero());
      EXPECT_NEAR(delayed.covariance_diag(3), 0.25, 1e-12);  // initial_velocity_std^2
      EXPECT_EQ(ekf.Estimate().stamp, tick.imu.stamp);
    }
  });
  EXPECT_TRUE(checked);
  EXPECT_EQ(ekf.diagnostics().late_poses, 0);
  EXPECT_EQ(ekf.diagnostics().restarts, 0);
}

TEST(EkfEstimatorTest, PoseAheadOfTheImuWaitsAndStalePoseIsDropped) {
  // zero latency with the pose handed over before the IMU sample of the same tick
  const TruthTrajectory truth(TrajectoryShape::Moving());
  SensorSimConfig sensors;
  sensors.mocap_latency_ticks = 0;
  EstimatorConfig config = FilterConfig(sensors);
  EkfEstimator ekf(config);
  SensorSimulator sim(truth, sensors, 4);
  double sq = 0.0;
  int n = 0;
  PoseInput old_pose;
  for (int k = 0; k <= 3000; ++k) {
    const SensorTick& tick = sim.Step();
    if (tick.has_pose) {
      ekf.OnPose(tick.pose);
      if (tick.t > 2.0 && tick.t < 2.005) {
        old_pose = tick.pose;
      }
    }
    if (tick.has_imu) {
      ekf.OnImu(tick.imu);
    }
    if (tick.t > 1.0 && tick.has_imu) {
      sq += (ekf.Estimate().p_WB - sim.truth().p_WB).squaredNorm();
      ++n;
    }
  }
  const double rms = std::sqrt(sq / n);
  std::cout << "zero latency, pose before IMU: RMS error " << rms * 1e3 << " mm\n";
  EXPECT_LT(rms, 1e-3);
  EXPECT_EQ(ekf.diagnostics().replaced_poses, 0);
  EXPECT_EQ(ekf.diagnostics().late_poses, 0);
  ekf.OnPose(old_pose);  // a second of latency: behind the delayed filter
  EXPECT_EQ(ekf.diagnostics().late_poses, 1);
}

TEST(EkfEstimatorTest, CovarianceStaysSymmetricPositiveDefinite) {
  const TruthTrajectory truth(TrajectoryShape::Moving());
  SensorSimConfig sensors;
  sensors.mocap_latency_ticks = 30;
  sensors.dropout_begin = 2.0;
  sensors.dropout_end = 2.5;
  EkfEstimator ekf(FilterConfig(sensors));
  SensorSimulator sim(truth, sensors, 8);
  int checked = 0;
  double min_eigenvalue = 1e300;
  Feed(&ekf, &sim, 4.0, [&](const SensorTick& tick, const SensorSimulator&) {
    if (!ekf.Estimate().valid || (!tick.has_pose && tick.tick % 50 != 0)) {
      return;
    }
    const auto& P = ekf.covariance();
    ASSERT_TRUE(P == P.transpose()) << tick.t;  // exactly, bit for bit
    const Eigen::SelfAdjointEigenSolver<ErrorCovariance::Matrix15> eigen(P);
    min_eigenvalue = std::min(min_eigenvalue, eigen.eigenvalues().minCoeff());
    ++checked;
  });
  std::cout << "covariance: " << checked << " checks, smallest eigenvalue " << min_eigenvalue
            << "\n";
  EXPECT_GT(checked, 300);
  EXPECT_GT(min_eigenvalue, 0.0);
  EXPECT_EQ(ekf.diagnostics().restarts, 0);
}

TEST(EkfEstimatorTest, PositionOnlyPosesConvergeOnAMovingFigure) {
  // no attitude from the poses: tilt from the accelerometer at the first pose (wrong by
  // the acceleration, here ~0.25 rad), the rest from the motion
  const TruthTrajectory truth(TrajectoryShape::Moving());
  SensorSimConfig sensors;
  EstimatorConfig config = FilterConfig(sensors);
  config.fuse_attitude = false;
  EkfEstimator ekf(config);
  SensorSimulator sim(truth, sensors, 13);
  double first_attitude = 0.0;
  double worst_late_attitude = 0.0;
  double late_sq = 0.0;
  int late_n = 0;
  Feed(&ekf, &sim, 8.0, [&](const SensorTick& tick, const SensorSimulator& s) {
    if (!tick.has_imu || !ekf.Estimate().valid) {
      return;
    }
    const double attitude = QuaternionLog(s.truth().q_WB.conjugate() * ekf.Estimate().q_WB).norm();
    if (first_attitude == 0.0) {
      first_attitude = attitude;
    }
    if (tick.t >= 5.0) {
      worst_late_attitude = std::max(worst_late_attitude, attitude);
      late_sq += (ekf.Estimate().p_WB - s.truth().p_WB).squaredNorm();
      ++late_n;
    }
  });
  const double late_rms = std::sqrt(late_sq / late_n);
  std::cout << "position-only poses: attitude error " << first_attitude * 1e3
            << " mrad at the start, worst " << worst_late_attitude * 1e3
            << " mrad after 5 s; position RMS " << late_rms * 1e3 << " mm\n";
  EXPECT_GT(first_attitude, 0.1);
  EXPECT_LT(worst_late_attitude, 8e-3);
  EXPECT_LT(late_rms, 0.5e-3);
  EXPECT_EQ(ekf.diagnostics().restarts, 0);
}

TEST(EkfEstimatorTest, IgnoresRepeatedAndNonFiniteInputs) {
  EkfEstimator ekf{EstimatorConfig()};
  ImuInput imu;
  imu.stamp = 0.0;
  ekf.OnImu(imu);
  ekf.OnImu(imu);  // same stamp
  imu.stamp = -0.01;
  ekf.OnImu(imu);  // back in time
  imu.stamp = 0.0025;
  imu.omega_B.x() = NAN;
  ekf.OnImu(imu);
  PoseInput pose;
  pose.stamp = 0.0;
  pose.p_WB.y() = INFINITY;
  ekf.OnPose(pose);
  EXPECT_EQ(ekf.diagnostics().rejected_inputs, 4);
  EXPECT_FALSE(ekf.Estimate().valid);
  pose.p_WB.y() = 1.0;
  ekf.OnPose(pose);
  EXPECT_TRUE(ekf.Estimate().valid);
  EXPECT_TRUE(ekf.Estimate().p_WB.allFinite());
}

// Two 3-dof measurements fused one after the other are the joint 6-dof Kalman update (the
// noises are independent): the second's innovation is its residual less what the first
// already corrected in its block. Checked against the update formed here in one step, on a
// covariance whose position and attitude errors are correlated (half a second of prediction
// with a specific force and a rotation couples them through the velocity).
TEST(ErrorCovarianceTest, SequentialFusionIsTheJointUpdate) {
  ErrorCovariance P;
  ErrorCovariance::Vector15 variances;
  variances << Eigen::Vector3d::Constant(0.01), Eigen::Vector3d::Constant(0.04),
      Eigen::Vector3d::Constant(0.002), Eigen::Vector3d::Constant(1e-5),
      Eigen::Vector3d::Constant(1e-3);
  P.SetDiagonal(variances);
  const ProcessNoise noise{0.01, 1e-4, 1e-5, 1e-7};
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1.0, 0.2).normalized();
  NavState s;
  for (int k = 0; k < 50; ++k) {
    NavState e = s;
    e.t = s.t + 0.01;
    e.p_WB = s.p_WB + 0.01 * s.v_WB;
    e.v_WB = s.v_WB + 0.01 * Eigen::Vector3d(1.5, -0.8, 0.3);
    e.q_WB = (s.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(0.005, axis))).normalized();
    P.Predict(s, e, noise, 9.81);
    s = e;
  }
  const ErrorCovariance::Matrix15 P0 = P.matrix();
  const double coupling =
      P0.block<3, 3>(ErrorCovariance::kPosition, ErrorCovariance::kAttitude).norm();
  const double position = P0.block<3, 3>(ErrorCovariance::kPosition, 0).norm();
  ASSERT_GT(coupling, 1e-3 * position);
  const Eigen::Vector3d r_position(0.02, -0.01, 0.03);
  const Eigen::Vector3d r_attitude(-0.004, 0.006, 0.002);
  const double v_position = 1e-4;
  const double v_attitude = 1e-3;
  ErrorCovariance::Vector15 dx = ErrorCovariance::Vector15::Zero();
  (void)P.Fuse(ErrorCovariance::kPosition, r_position, v_position, &dx);
  (void)P.Fuse(ErrorCovariance::kAttitude, r_attitude, v_attitude, &dx);

  Eigen::Matrix<double, 6, 15> H = Eigen::Matrix<double, 6, 15>::Zero();
  H.block<3, 3>(0, ErrorCovariance::kPosition).setIdentity();
  H.block<3, 3>(3, ErrorCovariance::kAttitude).setIdentity();
  Eigen::Matrix<double, 6, 1> noise_variances;
  noise_variances << Eigen::Vector3d::Constant(v_position), Eigen::Vector3d::Constant(v_attitude);
  const Eigen::Matrix<double, 6, 6> S =
      H * P0 * H.transpose() + Eigen::Matrix<double, 6, 6>(noise_variances.asDiagonal());
  const Eigen::Matrix<double, 15, 6> K = P0 * H.transpose() * S.inverse();
  Eigen::Matrix<double, 6, 1> residual;
  residual << r_position, r_attitude;
  const ErrorCovariance::Vector15 dx_joint = K * residual;
  const ErrorCovariance::Matrix15 P_joint = P0 - K * H * P0;
  EXPECT_LT((dx - dx_joint).norm(), 1e-9 * dx_joint.norm()) << dx.transpose() << "\n"
                                                            << dx_joint.transpose();
  EXPECT_LT((P.matrix() - P_joint).norm(), 1e-9 * P0.norm());
}

}  // namespace
}  // namespace deltabench::estimator::test
