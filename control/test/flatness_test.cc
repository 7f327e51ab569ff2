#include "control/flatness.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/constants.h"
#include "control/test/config_checks.h"
#include "control/trajectory.h"

namespace deltabench::control {
namespace {

constexpr double kG = 9.81;

// a 3-D figure eight (tilted plane) with a varying yaw
class EightReference {
 public:
  EightReference()
      : eight_(Eigen::Vector3d(0.0, 0.0, 1.5), 1.0, 1.5, 0.6, Eigen::Vector3d(0.0, 0.3, 1.0), 0.0,
               1.0) {}
  [[nodiscard]] FlatnessInput At(double t) const {
    const TrajectorySample s = eight_.Sample(t);
    FlatnessInput in;
    in.acceleration = s.a;
    in.jerk = s.j;
    in.velocity = s.v;
    in.yaw = 0.4 * std::sin(0.5 * t) + 0.3;
    in.yaw_rate = 0.2 * std::cos(0.5 * t);
    return in;
  }
  [[nodiscard]] TrajectorySample Sample(double t) const { return eight_.Sample(t); }
  [[nodiscard]] double period() const { return eight_.period(); }

 private:
  FigureEight eight_;
};

FlatnessConfig Config(const Eigen::Vector3d& drag) {
  FlatnessConfig config;
  config.rotor_drag = drag;
  return config;
}

// the ideal model's acceleration for thrust c along z_B and attitude R
Eigen::Vector3d ModelAcceleration(double c, const Eigen::Matrix3d& R, const Eigen::Vector3d& v,
                                  const Eigen::Vector3d& drag) {
  return c * R.col(2) - kG * Eigen::Vector3d::UnitZ() - R * drag.asDiagonal() * R.transpose() * v;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& s) {
  return 0.5 * Eigen::Vector3d(s(2, 1) - s(1, 2), s(0, 2) - s(2, 0), s(1, 0) - s(0, 1));
}

class FlatnessDrag : public ::testing::TestWithParam<Eigen::Vector3d> {};

TEST_P(FlatnessDrag, ModelReproducesAccelerationJerkAndAttitudeRates) {
  const Eigen::Vector3d drag = GetParam();
  const EightReference ref;
  FlatnessMap map(Config(drag));
  const double h = 3e-5;
  double worst_a = 0.0, worst_j = 0.0, worst_w = 0.0, worst_cdot = 0.0, worst_yaw = 0.0;
  double peak_j = 0.0, peak_w = 0.0, worst_j_analytic = 0.0;
  const int n = 400;
  for (int k = 0; k <= n; ++k) {
    const double t = 0.2 + ref.period() * k / n;
    const FlatnessOutput out = map.Compute(ref.At(t));
    const FlatnessOutput plus = map.Compute(ref.At(t + h));
    const FlatnessOutput minus = map.Compute(ref.At(t - h));
    ASSERT_FALSE(out.degenerate);
    const TrajectorySample s = ref.Sample(t);
    // acceleration: exact (algebraic)
    worst_a =
        std::max(worst_a, (ModelAcceleration(out.collective, out.R_WB, s.v, drag) - s.a).norm());
    // jerk: central difference of the model's acceleration along the map
    const Eigen::Vector3d a_plus =
        ModelAcceleration(plus.collective, plus.R_WB, ref.Sample(t + h).v, drag);
    const Eigen::Vector3d a_minus =
        ModelAcceleration(minus.collective, minus.R_WB, ref.Sample(t - h).v, drag);
    worst_j = std::max(worst_j, ((a_plus - a_minus) / (2 * h) - s.j).norm());
    // jerk of the model from the map's rates and thrust rate, analytically:
    // d/dt (c z_B - R D R^T v) = c_dot z_B + c R [w]x e3 - R ([w]x D - D [w]x) R^T v - R D R^T a
    {
      const Eigen::Matrix3d& R = out.R_WB;
      const Eigen::Vector3d& w = out.body_rates;
      Eigen::Matrix3d wx;
      wx << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
      const Eigen::Matrix3d D = drag.asDiagonal();
      const Eigen::Vector3d j_model =
          out.collective_rate * R.col(2) + out.collective * R * wx * Eigen::Vector3d::UnitZ() -
          R * (wx * D - D * wx) * R.transpose() * s.v - R * D * R.transpose() * s.a;
      worst_j_analytic = std::max(worst_j_analytic, (j_model - s.j).norm());
    }
    peak_j = std::max(peak_j, s.j.norm());
    // rates: R^T R_dot = [omega]x
    const Eigen::Vector3d w_fd = Vee(out.R_WB.transpose() * (plus.R_WB - minus.R_WB) / (2 * h));
    worst_w = std::max(worst_w, (w_fd - out.body_rates).norm());
    peak_w = std::max(peak_w, out.body_rates.norm());
    worst_cdot = std::max(
        worst_cdot, std::abs((plus.collective - minus.collective) / (2 * h) - out.collective_rate));
    // yaw (ZYX) of the attitude is the commanded one
    const double yaw = std::atan2(out.R_WB(1, 0), out.R_WB(0, 0));
    worst_yaw = std::max(worst_yaw, std::abs(std::remainder(yaw - ref.At(t).yaw, 2.0 * kPi)));
    EXPECT_NEAR(out.thrust, 1.382 * out.collective, 1e-12);
    EXPECT_LT((out.R_WB.transpose() * out.R_WB - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(out.R_WB.determinant(), 1.0, 1e-14);
  }
  std::printf(
      "drag (%.1f %.1f %.1f): |a err| %.2e, |j err| fd %.2e analytic %.2e (peak |j| %.3f), "
      "|w err| %.2e (peak |w| %.3f), |c_dot err| %.2e, yaw %.1e\n",
      drag.x(), drag.y(), drag.z(), worst_a, worst_j, worst_j_analytic, peak_j, worst_w, peak_w,
      worst_cdot, worst_yaw);
  EXPECT_LT(worst_a, 1e-9);
  EXPECT_LT(worst_j, 1e-6);
  EXPECT_LT(worst_j_analytic, 1e-9);
  EXPECT_LT(worst_w, 1e-6);
  EXPECT_LT(worst_cdot, 1e-6);
  EXPECT_LT(worst_yaw, 1e-12);
}

// the model integrated forward (RK4) with the map's thrust and rates follows the reference
TEST_P(FlatnessDrag, IntegratedModelTracksTheReference) {
  const Eigen::Vector3d drag = GetParam();
  const EightReference ref;
  FlatnessMap map(Config(drag));
  struct State {
    Eigen::Vector3d p, v;
    Eigen::Quaterniond q;
  };
  const double t0 = 0.0;
  State x{ref.Sample(t0).p, ref.Sample(t0).v, Eigen::Quaterniond(map.Compute(ref.At(t0)).R_WB)};
  auto derivative = [&](double t, const State& s, Eigen::Vector3d* dp, Eigen::Vector3d* dv,
                        Eigen::Vector4d* dq) {
    const FlatnessOutput out = map.Compute(ref.At(t));
    const Eigen::Matrix3d R = s.q.normalized().toRotationMatrix();
    *dp = s.v;
    *dv = ModelAcceleration(out.collective, R, s.v, drag);
    // q_dot = 0.5 q (0, omega)
    const Eigen::Quaterniond w(0.0, out.body_rates.x(), out.body_rates.y(), out.body_rates.z());
    *dq = 0.5 * (s.q * w).coeffs();
  };
  const double h = 2e-3;
  const double t_end = ref.period() + 1.0;
  const int steps = static_cast<int>(std::lround(t_end / h));
  for (int k = 0; k < steps; ++k) {
    const double t = t0 + k * h;
    Eigen::Vector3d p1, v1, p2, v2, p3, v3, p4, v4;
    Eigen::Vector4d q1, q2, q3, q4;
    derivative(t, x, &p1, &v1, &q1);
    auto shifted = [&](double f, const Eigen::Vector3d& dp, const Eigen::Vector3d& dv,
                       const Eigen::Vector4d& dq) {
      State y{x.p + f * dp, x.v + f * dv,
              Eigen::Quaterniond(Eigen::Vector4d(x.q.coeffs() + f * dq))};
      return y;
    };
    derivative(t + 0.5 * h, shifted(0.5 * h, p1, v1, q1), &p2, &v2, &q2);
    derivative(t + 0.5 * h, shifted(0.5 * h, p2, v2, q2), &p3, &v3, &q3);
    derivative(t + h, shifted(h, p3, v3, q3), &p4, &v4, &q4);
    x.p += h / 6.0 * (p1 + 2 * p2 + 2 * p3 + p4);
    x.v += h / 6.0 * (v1 + 2 * v2 + 2 * v3 + v4);
    x.q = Eigen::Quaterniond(Eigen::Vector4d(x.q.coeffs() + h / 6.0 * (q1 + 2 * q2 + 2 * q3 + q4)));
    x.q.normalize();
  }
  const double t = t0 + steps * h;
  const FlatnessOutput out = map.Compute(ref.At(t));
  const double angle = Eigen::AngleAxisd(out.R_WB.transpose() * x.q.toRotationMatrix()).angle();
  const double dp = (x.p - ref.Sample(t).p).norm();
  const double dv = (x.v - ref.Sample(t).v).norm();
  std::printf("after %.2f s: attitude %.2e rad, position %.2e m, velocity %.2e m/s\n", t, angle, dp,
              dv);
  EXPECT_LT(angle, 1e-8);
  EXPECT_LT(dp, 1e-8);
  EXPECT_LT(dv, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Drag, FlatnessDrag,
                         ::testing::Values(Eigen::Vector3d(0.0, 0.0, 0.0),
                                           Eigen::Vector3d(0.5, 0.4, 0.0),
                                           Eigen::Vector3d(0.6, 0.3, 0.2)));

TEST(Flatness, WithoutDragTheRatesAreTheClassicFormula) {
  FlatnessMap map(Config(Eigen::Vector3d::Zero()));
  FlatnessInput in;
  in.acceleration = Eigen::Vector3d(1.0, -2.0, 0.5);
  in.jerk = Eigen::Vector3d(0.3, 0.7, -1.1);
  in.velocity = Eigen::Vector3d(2.0, 1.0, 0.0);  // no effect without drag
  in.yaw = 0.7;
  in.yaw_rate = 0.4;
  const FlatnessOutput out = map.Compute(in);
  const Eigen::Vector3d alpha = in.acceleration + kG * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(out.collective, alpha.norm(), 1e-12);
  EXPECT_LT((out.R_WB.col(2) - alpha.normalized()).norm(), 1e-15);
  EXPECT_NEAR(out.body_rates.x(), -out.R_WB.col(1).dot(in.jerk) / out.collective, 1e-14);
  EXPECT_NEAR(out.body_rates.y(), out.R_WB.col(0).dot(in.jerk) / out.collective, 1e-14);
  // hover with a yaw rate: omega = (0, 0, psi_dot), c = g
  in = FlatnessInput{};
  in.yaw_rate = 0.4;
  const FlatnessOutput hover = map.Compute(in);
  EXPECT_LT((hover.body_rates - Eigen::Vector3d(0.0, 0.0, 0.4)).norm(), 1e-15);
  EXPECT_NEAR(hover.thrust, 1.382 * kG, 1e-12);
  // drag at hover speed: rotor drag tilts the thrust into the velocity (it must push against
  // the drag), and the thrust is m z_B^T (g z_W + d_z v)
  FlatnessMap dragged(Config(Eigen::Vector3d(0.5, 0.4, 0.0)));
  in = FlatnessInput{};
  in.velocity = Eigen::Vector3d(2.0, 0.0, 0.0);
  const FlatnessOutput cruise = dragged.Compute(in);
  EXPECT_NEAR(std::atan2(cruise.R_WB(0, 2), cruise.R_WB(2, 2)), std::atan(0.5 * 2.0 / kG), 1e-12);
  EXPECT_LT((ModelAcceleration(cruise.collective, cruise.R_WB, in.velocity,
                               Eigen::Vector3d(0.5, 0.4, 0.0)))
                .norm(),
            1e-12);
}

TEST(Flatness, FreeFallFallsBackWithoutNan) {
  FlatnessMap map(Config(Eigen::Vector3d(0.5, 0.4, 0.0)));
  FlatnessInput in;
  in.acceleration = Eigen::Vector3d(0.0, 0.0, -kG);  // a + g z_W = 0
  in.jerk = Eigen::Vector3d(1.0, 0.0, 0.0);
  in.yaw = 0.5;
  in.yaw_rate = 0.2;
  // fresh map: level at the commanded yaw, zero thrust
  const FlatnessOutput fresh = map.Compute(in);
  EXPECT_TRUE(fresh.degenerate);
  EXPECT_TRUE(fresh.R_WB.allFinite() && fresh.body_rates.allFinite());
  EXPECT_TRUE(std::isfinite(fresh.collective_rate));
  EXPECT_LT((fresh.R_WB.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_NEAR(std::atan2(fresh.R_WB(1, 0), fresh.R_WB(0, 0)), 0.5, 1e-15);
  EXPECT_NEAR(fresh.collective, 0.0, 1e-15);
  EXPECT_LT((fresh.body_rates - Eigen::Vector3d(0.0, 0.0, 0.2)).norm(), 1e-15);
  // after a tilted regular call: z_B kept, heading turned to the new yaw
  FlatnessInput tilted;
  tilted.acceleration = Eigen::Vector3d(3.0, 0.0, 0.0);
  const FlatnessOutput before = map.Compute(tilted);
  ASSERT_FALSE(before.degenerate);
  const FlatnessOutput after = map.Compute(in);
  EXPECT_TRUE(after.degenerate);
  EXPECT_LT((after.R_WB.col(2) - before.R_WB.col(2)).norm(), 1e-15);
  EXPECT_NEAR(after.R_WB.col(0).dot(Eigen::Vector3d(-std::sin(0.5), std::cos(0.5), 0.0)), 0.0,
              1e-15);
  // nearly free fall (1e-9 m/s^2 off): still finite, flagged
  in.acceleration.z() += 1e-9;
  const FlatnessOutput near = map.Compute(in);
  EXPECT_TRUE(near.degenerate);
  EXPECT_TRUE(near.R_WB.allFinite() && near.body_rates.allFinite());
  // Reset forgets the kept attitude
  map.Reset();
  EXPECT_LT((map.Compute(in).R_WB.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(Flatness, ValidatesItsConfig) {
  EXPECT_NO_THROW(ValidateFlatnessConfig(FlatnessConfig{}));
  test::ExpectEachChangeRejected<FlatnessConfig>(
      [](const FlatnessConfig& c) { ValidateFlatnessConfig(c); },
      {[](FlatnessConfig& c) { c.mass = 0.0; },
       [](FlatnessConfig& c) { c.degenerate_threshold = 0.0; },
       [](FlatnessConfig& c) { c.gravity = std::nan(""); }});
  // the map checks its config as it is built
  FlatnessConfig bad;
  bad.rotor_drag.y() = -0.1;
  EXPECT_THROW(FlatnessMap{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::control
