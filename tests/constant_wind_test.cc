// Hover in a constant wind (configs/vehicle.ini, no turbulence, the default noisy sensors):
// once the start transient has died, every built-in flight controller under test holds the
// hover point to within what its sensors and its structure explain. The bound is derived
// below from what the flight measures (the estimate's error, the noise of the error the
// controller sees and of its vertical setpoint); the figures are printed next to it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <tuple>
#include <vector>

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
  double window{0.0};         // m
  [[nodiscard]] double total() const { return rectification + transient + window; }
};

// What a window of the flight measures: the mean over [t0, end] of the error the
// controller sees (its estimate against the reference) and of the estimate's own error
// (estimate against the truth), the spread of the error's one-second means, and the
// noise of the vertical acceleration setpoint's P terms (px4).
struct Window {
  Eigen::Vector3d seen{Eigen::Vector3d::Zero()};      // mean(p_est - p_ref), m
  Eigen::Vector3d estimate{Eigen::Vector3d::Zero()};  // mean(p_est - p_true), m
  double seen_se{0.0};   // m: sd of the 1 s means of |p_est - p_ref| over sqrt(count)
  double sigma_az{0.0};  // m/s^2: sd of K_vp,z (K_p,z (p_ref,z - p_est,z) - v_est,z)
};

// The steady error a controller's structure leaves on its own estimate, from what the
// window measured (see the cases in the body).
Bound DeriveBound(const ScenarioConfig& config, const std::string& controller, double wind,
                  double peak_error, double t_window, const Window& w) {
  Bound b;
  const double g = config.vehicle.world.gravity;
  // The window's own noise: the error the controller sees wanders (the estimate's noise,
  // through the loop) with a correlation time of about a second, so its one-second means
  // are close to independent and the window mean's standard error is their sd over
  // sqrt(count); four of them.
  b.window = 4.0 * w.seen_se;
  if (controller == "px4") {
    const control::Px4Config& p = config.control.px4;
    // PX4's horizontal anti-windup runs only while |a_sp,xy| > |a_xy,prod| = |a_sp,xy| (1 +
    // a_z / g), i.e. while the vertical setpoint a_z < 0: zero-mean noise on a_z is rectified
    // into a mean velocity-error bias (2 / K_vp) (a_xy / g) E[max(-a_z, 0)], a position bias
    // of that over K_p. a_z's noise is that of its P terms on the estimate (MPC_Z_VEL_D_ACC
    // is 0; the integrator is slow), measured in the window: sigma_az; for a Gaussian
    // E[max(-a_z, 0)] = sigma_az / sqrt(2 pi). a_xy = g tan(tilt) at the trim in this wind.
    const physics::TrimSolution trim =
        physics::SolveTrim(config.vehicle, Eigen::Vector3d(wind, 0.0, 0.0), g);
    const Eigen::Vector3d z_B = trim.q_WB * Eigen::Vector3d::UnitZ();
    const double a_xy = g * z_B.head<2>().norm() / z_B.z();
    b.rectification =
        (2.0 / p.xy_vel_p) * (a_xy / g) * (w.sigma_az / std::sqrt(2.0 * M_PI)) / p.xy_p;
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

// The true steady error is the error the controller sees less the estimate's own error:
// mean(p - p_ref) = mean(p_est - p_ref) - mean(p_est - p). The controller answers for the
// first, bounded by what its structure leaves (rectification, transient) and the window's
// noise; the estimator for the second, measured here (the mocap's 0.3 mm white noise and
// the EKF's slow modes leave a fraction of a millimetre). Measured on this code: steady
// errors of 0.21 to 1.36 mm against bounds of 0.73 to 2.8 mm (the window's noise is most
// of them); px4's grows with the wind by 0.10, 0.32 and 0.72 mm at 1, 3 and 6 m/s where the
// rectification above predicts 0.10, 0.33 and 0.75 mm. (An anti-windup gain of 20 / K_vp
// in place of PX4's 2 / K_vp leaves 4.1 and 8.1 mm at 3 and 6 m/s, and fails.)
TEST_P(ConstantWindTest, NoSteadyErrorBeyondWhatTheSensorsExplain) {
  const auto& [controller, wind] = GetParam();
  // px4's slow integrator pole (0.21 1/s) needs a longer wait than the reference method's
  const double duration = controller == "px4" ? 45.0 : 20.0;
  const double t0 = controller == "px4" ? 35.0 : 12.0;
  const ScenarioConfig config =
      LoadScenario("configs/vehicle.ini",
                   {"controller.name=" + controller, "wind.speed=" + std::to_string(wind),
                    "wind.turbulence=none", "episode.duration=" + std::to_string(duration),
                    "episode.settle_time=0"});
  const control::Px4Config& px4 = config.control.px4;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d seen = Eigen::Vector3d::Zero();
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero();
  double az = 0.0;
  double az2 = 0.0;
  std::vector<Eigen::Vector3d> second_means;
  Eigen::Vector3d second = Eigen::Vector3d::Zero();
  long n = 0;
  long in_second = 0;
  EpisodeOptions options;
  options.on_tick = [&](const TickView& v) {
    const physics::TruthState& x = v.sim.state();
    if (x.t < t0 - 1e-9) return;
    const Eigen::Vector3d e_seen = v.estimate.p_WB - v.reference.p_WB;
    sum += x.p_WB - v.reference.p_WB;
    seen += e_seen;
    estimate += v.estimate.p_WB - x.p_WB;
    const double a = px4.z_vel_p * (-px4.z_p * e_seen.z() - v.estimate.v_WB.z());
    az += a;
    az2 += a * a;
    second += e_seen;
    ++n;
    if (++in_second == 1000) {  // 1 s of 1 ms ticks
      second_means.push_back(second / 1000.0);
      second.setZero();
      in_second = 0;
    }
  };
  const EpisodeResult r = RunEpisode(config, options);
  ASSERT_EQ(StatusName(r.status), "ok") << r.reason;
  ASSERT_GT(n, 0);
  ASSERT_GE(second_means.size(), 8u);
  const double count = static_cast<double>(n);
  const Eigen::Vector3d mean = sum / count;
  Window w;
  w.seen = seen / count;
  w.estimate = estimate / count;
  w.sigma_az = std::sqrt(std::max(az2 / count - (az / count) * (az / count), 0.0));
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& s : second_means) m += s;
  m /= static_cast<double>(second_means.size());
  double spread = 0.0;
  for (const Eigen::Vector3d& s : second_means) spread += (s - m).squaredNorm();
  const double k = static_cast<double>(second_means.size());
  w.seen_se = std::sqrt(spread / (k - 1.0)) / std::sqrt(k);
  const Bound bound = DeriveBound(config, controller, wind, r.metrics.base_max_error, t0, w);
  std::cout << "measured: " << controller << " in " << wind << " m/s: steady error "
            << mean.norm() * 1e3 << " mm (along the wind " << mean.x() * 1e3
            << " mm), seen by the controller " << w.seen.norm() * 1e3 << " mm, bound "
            << bound.total() * 1e3 << " mm (rectification " << bound.rectification * 1e3
            << " from sigma_az " << w.sigma_az << " m/s^2, transient " << bound.transient * 1e3
            << ", window " << bound.window * 1e3 << "); the estimate's own error "
            << w.estimate.norm() * 1e3 << " mm; peak " << r.metrics.base_max_error * 1e3 << " mm\n";
  EXPECT_LT(w.seen.norm(), bound.total());
  EXPECT_LT(mean.norm(), bound.total() + w.estimate.norm());
}

INSTANTIATE_TEST_SUITE_P(BuiltIns, ConstantWindTest,
                         testing::Combine(testing::Values("px4", "ndob", "ndob_hpf", "eso"),
                                          testing::Values(0.0, 1.0, 3.0, 6.0)),
                         [](const testing::TestParamInfo<Case>& p) {
                           return std::get<0>(p.param) + "_" +
                                  std::to_string(static_cast<int>(std::get<1>(p.param))) + "mps";
                         });

// With ideal sensors the steady state of the closed loop in Bullet is the trim solver's
// (physics/trim.h): the same attitude and thrust.
TEST(ConstantWindTest, SteadyFlightIsTheTrim) {
  const double wind = 3.0;
  const ScenarioConfig config = LoadScenario(
      "configs/vehicle.ini",
      {"controller.name=ndob", "wind.speed=3", "sensors.ideal=true", "episode.duration=20"});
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
