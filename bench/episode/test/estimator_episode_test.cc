// The flight computer's state estimate in closed loop (docs/validation.md, "State
// estimate"): consistent over seeded episodes, compensating the motion capture's delay,
// coasting through a drop-out on the IMU, and rejecting a configuration it cannot run.

#include <gtest/gtest.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/io/errors.h"
#include "bench/scenario/scenario.h"

namespace deltabench::bench {
namespace {

// Calls `visit(truth, estimate)` after the ticks of the episode of `config` + `sets` at
// which the controller flies (every 10th, 100 Hz), once the estimate has started: the
// estimate it flies on against the truth then; returns the result. (The IMU samples every
// other tick, so the EKF's estimate holds for those times.)
template <typename F>
EpisodeResult Fly(const std::string& config, const std::vector<std::string>& sets, F visit) {
  Episode episode(LoadScenario(config, sets), {});
  while (episode.Step()) {
    const TickView v = episode.view();
    const physics::TruthState& s = v.sim.state();
    if (v.estimate.valid && s.tick % 10 == 0) visit(s, v.estimate);
  }
  return episode.Finish();
}

// Normalised estimation error squared of a 3-vector error with the variances `var`.
double Nees(const Eigen::Vector3d& error, const Eigen::Vector3d& var) {
  return error.cwiseAbs2().cwiseQuotient(var).sum();
}

// Over 50 seeded hover episodes the EKF's position and velocity errors are consistent with
// its covariance: each episode's NEES, averaged over its IMU ticks from 2 s on, averaged
// over the 50 episodes. The covariance is the filter's diagonal (the cross terms of a
// near-hover flight are small), of its delayed state (one pose latency of IMU noise less
// than the output's). A consistent filter's NEES has mean 3 (three axes). The bounds, from
// the measured spread: the episodes are independent, so the 50-episode average has the
// standard error se = sd(episode averages) / sqrt(50) (measured 0.086 for position, 0.10
// for velocity: a time average of errors that correlate over seconds spreads nearly as
// chi2(3) does, so chi2(150) / 50's band, 2.36 to 3.72, was about 2 se too wide on each
// side). Below: 3 - 4 se (a filter whose covariance is 11 to 13 % too large fails; it
// cannot come out lower by chance). Above, the filter is measured overconfident, 3.37
// (position) and 3.14 (velocity): per axis 1.07-1.26 instead of 1 (the simulated IMU's
// point samples and Bullet's semi-implicit integration are errors it does not model;
// docs/validation.md discusses it), so the upper bound stays chi2's 3.72, 10 % above what
// is measured. (With the filter's accelerometer noise variance 1.5 times the sensor's,
// velocity NEES falls to 2.45: below 3 - 4 se, 2.71, inside chi2's band; doubled, to
// 2.07. Position NEES hardly moves with it, 3.14 and 3.02: the motion capture holds it.)
TEST(EstimatorEpisodeTest, EkfIsConsistentOverFiftyEpisodes) {
  constexpr int kEpisodes = 50;
  double nees_p = 0.0, nees_v = 0.0;
  double sq_p = 0.0, sq_v = 0.0;
  for (int seed = 1; seed <= kEpisodes; ++seed) {
    double sum_p = 0.0, sum_v = 0.0;
    long n = 0;
    Fly("configs/vehicle.ini",
        {"episode.duration=4", "episode.seed=" + std::to_string(seed), "controller.name=ndob",
         "payload.mass=0"},
        [&](const physics::TruthState& s, const messages::StateEstimate& e) {
          if (s.t < 2.0) return;
          const auto& c = e.covariance_diag;
          sum_p += Nees(e.p_WB - s.p_WB, c.segment<3>(0));
          sum_v += Nees(e.v_WB - s.v_WB, c.segment<3>(3));
          ++n;
        });
    ASSERT_GT(n, 0);
    nees_p += sum_p / static_cast<double>(n) / kEpisodes;
    nees_v += sum_v / static_cast<double>(n) / kEpisodes;
    sq_p += std::pow(sum_p / static_cast<double>(n), 2) / kEpisodes;
    sq_v += std::pow(sum_v / static_cast<double>(n), 2) / kEpisodes;
  }
  // the standard error of each average: the spread of the episodes' own averages
  const double se_p =
      std::sqrt((sq_p - nees_p * nees_p) * kEpisodes / (kEpisodes - 1.0) / kEpisodes);
  const double se_v =
      std::sqrt((sq_v - nees_v * nees_v) * kEpisodes / (kEpisodes - 1.0) / kEpisodes);
  std::cout << "[ measured ] standard errors: position " << se_p << ", velocity " << se_v << "\n";
  const boost::math::chi_squared band(3 * kEpisodes);
  const double hi = boost::math::quantile(band, 0.975) / kEpisodes;
  std::cout << "[ measured ] average NEES over " << kEpisodes << " episodes: position " << nees_p
            << ", velocity " << nees_v << " (lower bounds " << 3.0 - 4.0 * se_p << ", "
            << 3.0 - 4.0 * se_v << "; upper " << hi << ")\n";
  EXPECT_GE(nees_p, 3.0 - 4.0 * se_p);
  EXPECT_LE(nees_p, hi);
  EXPECT_GE(nees_v, 3.0 - 4.0 * se_v);
  EXPECT_LE(nees_v, hi);
}

// The EKF's bias estimates converge to the sensors' biases (drawn at turn-on, 0.03 m/s^2
// and 0.002 rad/s per axis, then random-walking): after 15 s of hover on 5 seeds each bias
// error is below a third of its turn-on spread.
TEST(EstimatorEpisodeTest, BiasEstimatesConvergeToTheSensorBiases) {
  for (int seed = 1; seed <= 5; ++seed) {
    Episode episode(LoadScenario("configs/vehicle.ini",
                                 {"episode.duration=15", "episode.seed=" + std::to_string(seed),
                                  "controller.name=ndob", "payload.mass=0"}),
                    {});
    while (episode.Step()) {
    }
    const TickView v = episode.view();
    const double accel = (v.estimate.accel_bias_B - v.sensors.imu().accel_bias()).norm();
    const double gyro = (v.estimate.gyro_bias_B - v.sensors.imu().gyro_bias()).norm();
    const double accel0 = v.sensors.imu().accel_bias().norm();
    const double gyro0 = v.sensors.imu().gyro_bias().norm();
    std::cout << "[ measured ] seed " << seed << ": accelerometer bias error " << accel
              << " m/s^2 (bias " << accel0 << "), gyro bias error " << gyro << " rad/s (bias "
              << gyro0 << ")\n";
    EXPECT_LT(accel, 0.01);
    EXPECT_LT(gyro, 0.002 / 3.0);
  }
}

// The estimate the controller flies on, against the truth then, while the vehicle flies the
// figure-eight at up to 1.5 m/s: with motion-capture latencies of 10, 30 and 50 ms the raw
// sample is off by about the distance flown in the latency, the EKF's estimate (fused at the
// stamp, predicted to now by the IMU) by a fraction of a millimetre that hardly grows.
TEST(EstimatorEpisodeTest, DelayCompensationHoldsTheCurrentPosition) {
  double ekf_rms[3] = {0, 0, 0}, raw_rms[3] = {0, 0, 0};
  const char* latencies[3] = {"0.01", "0.03", "0.05"};
  for (int l = 0; l < 3; ++l) {
    for (const char* type : {"ekf", "raw"}) {
      double sum = 0.0;
      long n = 0;
      Fly("configs/figure_eight_wind.ini",
          {std::string("estimator.type=") + type, std::string("mocap.latency=") + latencies[l],
           "episode.duration=10", "wind.turbulence=none"},
          [&](const physics::TruthState& s, const messages::StateEstimate& e) {
            if (s.t < 4.0) return;
            sum += (e.p_WB - s.p_WB).squaredNorm();
            ++n;
          });
      ASSERT_GT(n, 0);
      (std::string(type) == "ekf" ? ekf_rms : raw_rms)[l] = std::sqrt(sum / static_cast<double>(n));
    }
    std::cout << "[ measured ] mocap latency " << latencies[l] << " s: current position error "
              << "RMS ekf " << ekf_rms[l] * 1e3 << " mm, raw " << raw_rms[l] * 1e3 << " mm\n";
  }
  for (int l = 0; l < 3; ++l) {
    EXPECT_LT(ekf_rms[l], 1e-3);               // below 1 mm at every latency
    EXPECT_GT(raw_rms[l], 10.0 * ekf_rms[l]);  // the raw sample is the latency behind
  }
  EXPECT_LT(ekf_rms[2], 1.5 * ekf_rms[0]);  // the estimate's error hardly grows
  EXPECT_GT(raw_rms[2], 3.0 * raw_rms[0]);  // the raw sample's grows with the latency
}

// A 0.5 s motion-capture drop-out (`mocap.dropout`) in hover: the EKF coasts on the IMU (the
// error stays bounded), its position variance grows during the gap and falls back after the
// poses return, and the error recovers within 0.3 s.
TEST(EstimatorEpisodeTest, CoastsThroughADropoutAndRecovers) {
  double var_before = 0.0, var_end_of_gap = 0.0, var_after = 0.0;
  double worst_in_gap = 0.0, worst_after = 0.0;
  const EpisodeResult r =
      Fly("configs/vehicle.ini",
          {"episode.duration=5", "controller.name=ndob", "events.gap=2 mocap.dropout duration=0.5"},
          [&](const physics::TruthState& s, const messages::StateEstimate& e) {
            const double var = e.covariance_diag.segment<3>(0).sum();
            const double err = (e.p_WB - s.p_WB).norm();
            if (s.t > 1.9 && s.t <= 2.0) var_before = var;
            if (s.t > 2.0 && s.t <= 2.5 + 0.01) {  // the gap, and its last pose's latency
              var_end_of_gap = std::max(var_end_of_gap, var);
              worst_in_gap = std::max(worst_in_gap, err);
            }
            if (s.t >= 2.8 && s.t <= 3.5) {
              var_after = std::max(var_after, var);
              worst_after = std::max(worst_after, err);
            }
          });
  ASSERT_EQ(StatusName(r.status), "ok") << r.reason;
  std::cout << "[ measured ] drop-out: position variance " << var_before << " -> " << var_end_of_gap
            << " -> " << var_after << " m^2; worst error in the gap " << worst_in_gap * 1e3
            << " mm, after " << worst_after * 1e3 << " mm\n";
  EXPECT_GT(var_end_of_gap, 10.0 * var_before);
  EXPECT_LT(var_after, 0.1 * var_end_of_gap);
  EXPECT_LT(worst_in_gap, 10e-3);
  EXPECT_LT(worst_after, 1e-3);
}

// What the estimator cannot run is an input error naming the keys.
TEST(EstimatorEpisodeTest, BadConfigurationIsAnInputErrorNamingTheKey) {
  const auto error = [](const std::vector<std::string>& sets) -> std::string {
    try {
      (void)LoadScenario("configs/vehicle.ini", sets);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error({"estimator.accel_noise_density=-1"}).find("estimator.accel_noise_density"),
            std::string::npos);
  EXPECT_NE(error({"estimator.type=kalman"}).find("estimator.type"), std::string::npos);
  EXPECT_NE(error({"estimator.fusion_horizon=0"}).find("estimator.fusion_horizon"),
            std::string::npos);
  // a latency beyond the buffer: the message names the horizon and where the latency came from
  const std::string beyond = error({"mocap.latency=0.2"});
  EXPECT_NE(beyond.find("estimator.fusion_horizon"), std::string::npos) << beyond;
  EXPECT_NE(beyond.find("mocap.latency"), std::string::npos) << beyond;
  EXPECT_EQ(error({"mocap.latency=0.2", "estimator.fusion_horizon=0.5"}), "");
}

}  // namespace
}  // namespace deltabench::bench
