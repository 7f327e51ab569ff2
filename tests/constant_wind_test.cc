// Hover in a constant wind (configs/vehicle.ini, no turbulence, the default noisy sensors):
// once the start transient has died, every built-in flight controller under test holds the
// hover point to within what its sensors and its structure explain. The bound is derived
// below, not measured; the measured figures are printed next to it.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <tuple>

#include "bench/episode/episode.h"
#include "bench/scenario/scenario.h"
#include "physics/trim.h"

namespace deltabench::bench {
namespace {

// The slowest real pole [1/s] of the linearised horizontal cascade a = K_vp (v_sp - v) +
// K_vi int(v_sp - v) - K_vd a, v_sp = -K_p x, x'' = a:
//   (1 + K_vd) s^3 + K_vp s^2 + (K_vp K_p + K_vi) s + K_vi K_p = 0,
// by bisection between s = -K_p and 0: f(0) = K_vi K_p > 0 and f(-K_p) = -K_p^3 (1 + K_vd)
// < 0, so the integrator's real pole lies there (0.213 1/s for PX4's gains, 0.28 1/s for the
// reference method's).
double SlowestPole(double k_p, double k_vp, double k_vi, double k_vd) {
  auto f = [&](double s) {
    return (1.0 + k_vd) * s * s * s + k_vp * s * s + (k_vp * k_p + k_vi) * s + k_vi * k_p;
  };
  if (k_vi <= 0.0) return k_p;  // no integrator: the P loops alone
  double lo = -k_p;
  double hi = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? hi : lo) = mid;
  }
  return -0.5 * (lo + hi);
}

struct Bound {
  double rectification{0.0};  // m
  double transient{0.0};      // m
  double noise{0.0};          // m
  [[nodiscard]] double total() const { return rectification + transient + noise; }
};

// The steady error a controller's structure and sensors leave (see the cases in the body).
Bound DeriveBound(const ScenarioConfig& config, const std::string& controller, double wind,
                  double peak_error, double t_window) {
  Bound b;
  const double g = config.vehicle.world.gravity;
  const physics::SensorConfig& s = config.sensors;
  // The window mean of the noise-driven motion. The controllers fly on the estimate, which
  // at low frequency follows the motion capture's mean: its error, averaged over the
  // window, has a standard deviation of at most the pose noise sigma_p per axis (the
  // estimator's slow error modes, bias and attitude, correlate over seconds, so the mean
  // does not average down as 1/sqrt(N)); the IMU noise and bias reach it through paths with
  // zero gain at zero frequency. Four standard deviations of the norm of three axes:
  // 4 sqrt(3) sigma_p (2.1 mm with the default 0.3 mm).
  b.noise = 4.0 * std::sqrt(3.0) * config.sensors.mocap.position_noise_std;
  if (controller == "px4") {
    const control::Px4Config& p = config.control.px4;
    // PX4's horizontal anti-windup runs only while |a_sp,xy| > |a_xy,prod| = |a_sp,xy| (1 +
    // a_z / g), i.e. while the vertical setpoint a_z < 0: zero-mean noise on a_z is rectified
    // into a mean velocity-error bias (2 / K_vp) (a_xy / g) E[max(-a_z, 0)], a position bias
    // of that over K_p. a_z's noise: K_vp,z times the mocap velocity noise (differenced
    // positions, sqrt(2) sigma_p / T) and the position term K_p,z sigma_p; for a Gaussian
    // E[max(-a_z, 0)] = sigma / sqrt(2 pi) (a mocap velocity filter would only lower it).
    // a_xy = g tan(tilt) at the trim in this wind.
    const double sigma_p = s.mocap.position_noise_std;
    const double sigma_v = std::sqrt(2.0) * sigma_p * s.mocap.rate_hz;
    const double sigma_az = p.z_vel_p * std::hypot(sigma_v, p.z_p * sigma_p);
    const physics::TrimSolution trim =
        physics::SolveTrim(config.vehicle, Eigen::Vector3d(wind, 0.0, 0.0), g);
    const Eigen::Vector3d z_B = trim.q_WB * Eigen::Vector3d::UnitZ();
    const double a_xy = g * z_B.head<2>().norm() / z_B.z();
    b.rectification =
        (2.0 / p.xy_vel_p) * (a_xy / g) * (sigma_az / std::sqrt(2.0 * M_PI)) / p.xy_p;
    b.transient =
        peak_error * std::exp(-SlowestPole(p.xy_p, p.xy_vel_p, p.xy_vel_i, p.xy_vel_d) * t_window);
  } else {
    // the reference method: integral action (and the estimate) take the steady force; its
    // anti-windup only stops integrating into an active limit, which none of these winds
    // reaches (integral_limit 3 m/s^2, compensation_max 5 m/s^2), so nothing rectifies
    const control::ReferenceControllerConfig& r = config.control.reference_method;
    b.transient = peak_error *
                  std::exp(-SlowestPole(r.xy_pos_p, r.xy_vel_p, r.xy_vel_i, r.xy_vel_d) * t_window);
  }
  return b;
}

using Case = std::tuple<std::string, double>;  // controller, wind speed [m/s]

class ConstantWindTest : public testing::TestWithParam<Case> {};

TEST_P(ConstantWindTest, NoSteadyErrorBeyondWhatTheSensorsExplain) {
  const auto& [controller, wind] = GetParam();
  // px4's slow integrator pole (0.21 1/s) needs a longer wait than the reference method's
  const double duration = controller == "px4" ? 45.0 : 20.0;
  const double t0 = controller == "px4" ? 35.0 : 12.0;
  const ScenarioConfig config = LoadScenario(
      "configs/vehicle.ini",
      {"controller.name=" + controller, "wind.speed=" + std::to_string(wind),
       "wind.turbulence=none", "episode.duration=" + std::to_string(duration),
       "episode.settle_time=0"});
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  long n = 0;
  EpisodeOptions options;
  options.on_tick = [&](const TickView& v) {
    if (v.sim.state().t >= t0 - 1e-9) {
      sum += v.sim.state().p_WB - v.reference.p_WB;
      ++n;
    }
  };
  const EpisodeResult r = RunEpisode(config, options);
  ASSERT_EQ(StatusName(r.status), "ok") << r.reason;
  ASSERT_GT(n, 0);
  const Eigen::Vector3d mean = sum / static_cast<double>(n);
  const Bound bound = DeriveBound(config, controller, wind, r.metrics.base_max_error, t0);
  std::cout << "measured: " << controller << " in " << wind << " m/s: steady error "
            << mean.norm() * 1e3 << " mm (along the wind " << mean.x() * 1e3
            << " mm), bound " << bound.total() * 1e3 << " mm (rectification "
            << bound.rectification * 1e3 << ", transient " << bound.transient * 1e3
            << ", noise " << bound.noise * 1e3 << "); peak " << r.metrics.base_max_error * 1e3
            << " mm\n";
  EXPECT_LT(mean.norm(), bound.total());
}

INSTANTIATE_TEST_SUITE_P(
    BuiltIns, ConstantWindTest,
    testing::Combine(testing::Values("px4", "ndob", "ndob_hpf", "eso"),
                     testing::Values(0.0, 1.0, 3.0, 6.0)),
    [](const testing::TestParamInfo<Case>& p) {
      return std::get<0>(p.param) + "_" + std::to_string(static_cast<int>(std::get<1>(p.param))) +
             "mps";
    });

// With ideal sensors the steady state of the closed loop in Bullet is the trim solver's
// (physics/trim.h): the same attitude and thrust.
TEST(ConstantWindTest, SteadyFlightIsTheTrim) {
  const double wind = 3.0;
  const ScenarioConfig config =
      LoadScenario("configs/vehicle.ini", {"controller.name=ndob", "wind.speed=3",
                                           "sensors.ideal=true", "episode.duration=20"});
  physics::TruthState last;
  EpisodeOptions options;
  options.on_tick = [&](const TickView& v) { last = v.sim.state(); };
  const EpisodeResult r = RunEpisode(config, options);
  ASSERT_EQ(StatusName(r.status), "ok") << r.reason;
  const physics::TrimSolution trim = physics::SolveTrim(
      config.vehicle, Eigen::Vector3d(wind, 0.0, 0.0), config.vehicle.world.gravity);
  ASSERT_TRUE(trim.converged);
  const double angle = trim.q_WB.angularDistance(last.q_WB);
  const double thrust = config.vehicle.quad.k_f * last.motor_omega.squaredNorm();
  std::cout << "measured: steady flight vs trim: attitude " << angle * 180.0 / M_PI
            << " deg apart, thrust " << thrust << " N vs " << trim.thrust << " N, drag "
            << last.aero_force_W.transpose() << " N vs " << trim.aero_force_W.transpose() << "\n";
  EXPECT_LT(angle, 1e-3);
  EXPECT_NEAR(thrust, trim.thrust, 1e-3 * trim.thrust);
  EXPECT_LT((last.aero_force_W - trim.aero_force_W).norm(), 1e-3);
}

}  // namespace
}  // namespace deltabench::bench
