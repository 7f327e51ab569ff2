#include "control/effector_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <stdexcept>
#include <vector>
#include "common/constants.h"

namespace deltabench::control {
namespace {

using Complex = std::complex<double>;

const Eigen::Vector3d kCentre(0.0, 0.0, -0.14);  // m, frame A, inside the workspace

// servo feedback quantisation (model.md §2): 4096 counts per turn, 0.229 rpm per count
constexpr double kAngleCount = 2.0 * kPi / 4096.0;
constexpr double kRateCount = 0.229 * 2.0 * kPi / 60.0;
double Quantise(double x, double count) { return count * std::round(x / count); }

struct Motion {
  Eigen::Vector3d direction;  // unit
  double amplitude;           // m
  double frequency;           // Hz
  [[nodiscard]] double w() const { return 2.0 * kPi * frequency; }
  [[nodiscard]] Eigen::Vector3d p(double t) const {
    return kCentre + amplitude * std::sin(w() * t) * direction;
  }
  [[nodiscard]] Eigen::Vector3d v(double t) const {
    return amplitude * w() * std::cos(w() * t) * direction;
  }
};

// q and q_dot of the motion at t, through the inverse kinematics
void Joints(const DeltaKinematics& kin, const Motion& m, double t, bool quantise,
            Eigen::Vector3d* q, Eigen::Vector3d* q_dot) {
  *q = kin.Inverse(m.p(t));
  *q_dot = kin.JointVelocity(*q, m.v(t));
  if (quantise) {
    for (int i = 0; i < 3; ++i) {
      (*q)(i) = Quantise((*q)(i), kAngleCount);
      (*q_dot)(i) = Quantise((*q_dot)(i), kRateCount);
    }
  }
}

// least-squares complex gain of y relative to a reference sin(w t_k) (G = A + jB for
// y ~ A sin + B cos)
Complex FitGain(const std::vector<double>& t, const std::vector<double>& y, double w) {
  const int n = static_cast<int>(t.size());
  Eigen::MatrixXd basis(n, 2);
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    basis(i, 0) = std::sin(w * t[static_cast<std::size_t>(i)]);
    basis(i, 1) = std::cos(w * t[static_cast<std::size_t>(i)]);
    rhs(i) = y[static_cast<std::size_t>(i)];
  }
  const Eigen::Vector2d ab = basis.colPivHouseholderQr().solve(rhs);
  return {ab(0), ab(1)};
}

struct Fit {
  Complex gain;        // estimate relative to the true acceleration (along the motion)
  double cross{0.0};   // largest off-axis component relative to the peak acceleration
  Complex force_gain;  // f_high . R d relative to -m * true acceleration
};

// runs the motion for `seconds`, fits over the last 3 s
Fit RunMotion(const EffectorEstimatorConfig& config, const Motion& m, const Eigen::Matrix3d& R_WA,
              bool quantise, double seconds = 5.0) {
  const DeltaGeometry geometry;
  const DeltaKinematics kin(geometry);
  EffectorEstimator est(config, geometry);
  const double dt = 1.0 / config.rate_hz;
  const double peak = m.amplitude * m.w() * m.w();
  const double mass = config.payload_mass + config.moving_mass;
  std::vector<double> ts, along, force;
  Fit fit;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    Eigen::Vector3d q, q_dot;
    Joints(kin, m, t, quantise, &q, &q_dot);
    est.Update(q, q_dot, R_WA);
    EXPECT_TRUE(est.valid());
    if (t < seconds - 3.0) continue;
    ts.push_back(t);
    // true acceleration: -A w^2 sin(w t) d, so the reference signal is -sin(w t)
    along.push_back(-est.a_AE().dot(m.direction) / peak);
    const Eigen::Vector3d off = est.a_AE() - est.a_AE().dot(m.direction) * m.direction;
    fit.cross = std::max(fit.cross, off.norm() / peak);
    // f_high = -m a_W = m A w^2 sin(w t) R d: relative to sin(w t) the gain is +1 (a wrong
    // sign gives -1)
    force.push_back(est.f_high().dot(R_WA * m.direction) / (mass * peak));
  }
  fit.gain = FitGain(ts, along, m.w());
  fit.force_gain = FitGain(ts, force, m.w());
  return fit;
}

double Deg(const Complex& z) { return std::arg(z) * 180.0 / kPi; }

Eigen::Matrix3d SomeAttitude() {
  return Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, -1.0, 0.2).normalized()).toRotationMatrix();
}

TEST(EffectorEstimator, AccelerationMatchesTheAnalyticSinusoid) {
  EffectorEstimatorConfig config;  // 100 Hz, LP 20 Hz
  const DeltaKinematics kin{DeltaGeometry{}};
  // 2 Hz, 2 cm: peak acceleration 3.16 m/s^2 (about 0.3 g, the study's fast case)
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1),
                                     Eigen::Vector3d(1, 1, -1).normalized()}) {
    const Motion m{dir, 0.02, 2.0};
    ASSERT_TRUE(kin.InWorkspace(kCentre + 0.02 * dir));
    ASSERT_TRUE(kin.InWorkspace(kCentre - 0.02 * dir));
    const Fit fit = RunMotion(config, m, SomeAttitude(), false);
    const EffectorEstimator est(config, DeltaGeometry{});
    const Complex predicted = est.AccelerationResponse(2.0);
    std::printf(
        "dir (%.2f %.2f %.2f): gain %.5f phase %.3f deg (chain %.5f, %.3f deg), "
        "cross %.2e\n",
        dir.x(), dir.y(), dir.z(), std::abs(fit.gain), Deg(fit.gain), std::abs(predicted),
        Deg(predicted), fit.cross);
    // the estimate is the exact chain response (difference + LP) of the true acceleration
    EXPECT_NEAR(std::abs(fit.gain), std::abs(predicted), 1e-4);
    EXPECT_NEAR(Deg(fit.gain), Deg(predicted), 0.01);
    // against the truth: amplitude within 1 %, lag 10.6 deg at 2 Hz (3.6 deg from the
    // backward difference, 7.0 deg from the 20 Hz LP)
    EXPECT_NEAR(std::abs(fit.gain), 1.0, 0.01);
    EXPECT_NEAR(Deg(fit.gain), -10.6, 0.1);
    EXPECT_LT(fit.cross, 1e-3);
  }
}

TEST(EffectorEstimator, QuantisedEncodersStillGiveTheAcceleration) {
  EffectorEstimatorConfig config;
  const Motion m{Eigen::Vector3d(1, 1, -1).normalized(), 0.02, 2.0};
  const Fit fit = RunMotion(config, m, Eigen::Matrix3d::Identity(), true);
  const Complex predicted = EffectorEstimator(config, DeltaGeometry{}).AccelerationResponse(2.0);
  std::printf("quantised: gain %.4f phase %.3f deg (chain %.4f, %.3f deg), cross %.3f\n",
              std::abs(fit.gain), Deg(fit.gain), std::abs(predicted), Deg(predicted), fit.cross);
  // measured: 0.9994 / -10.631 deg vs the chain 0.9993 / -10.634 deg; off-axis noise ~2 %
  EXPECT_NEAR(std::abs(fit.gain) / std::abs(predicted), 1.0, 0.01);
  EXPECT_NEAR(Deg(fit.gain), Deg(predicted), 0.5);
  EXPECT_LT(fit.cross, 0.05);
}

TEST(EffectorEstimator, ReactionOpposesThePayloadAcceleration) {
  EffectorEstimatorConfig config;
  config.payload_mass = 0.4;
  config.moving_mass = 0.05;
  config.high_pass_cutoff_hz = 0.5;  // well below the 2 Hz motion
  const Motion m{Eigen::Vector3d(0, 1, 0), 0.02, 2.0};
  const Eigen::Matrix3d R = SomeAttitude();
  for (EffectorHighPass kind : {EffectorHighPass::kComplementary, EffectorHighPass::kButterworth}) {
    config.high_pass = kind;
    const Fit fit = RunMotion(config, m, R, false, 8.0);
    std::printf("reaction gain %.4f phase %.2f deg (acceleration gain %.4f, %.2f deg)\n",
                std::abs(fit.force_gain), Deg(fit.force_gain), std::abs(fit.gain), Deg(fit.gain));
    // f_high ~ -m a: the fitted gain of f_high . (R d) / (-m a) is near +1, not -1, and
    // equals the chain (difference, LP) times the high-pass at 2 Hz
    const BiquadCoefficients lp = DesignButterworth2(FilterKind::kLowPass, 0.5, 100.0);
    const BiquadCoefficients hp = DesignButterworth2(FilterKind::kHighPass, 0.5, 100.0);
    const Complex high = kind == EffectorHighPass::kComplementary ? 1.0 - lp.Response(2.0, 100.0)
                                                                  : hp.Response(2.0, 100.0);
    const Complex expected =
        EffectorEstimator(config, DeltaGeometry{}).AccelerationResponse(2.0) * high;
    EXPECT_LT(std::abs(fit.force_gain - expected), 1e-4);
    EXPECT_GT(fit.force_gain.real(), 0.9);
    EXPECT_NEAR(std::abs(fit.force_gain), 1.0, 0.1);
    EXPECT_LT(std::abs(Deg(fit.force_gain)), 15.0);
  }
  // the instantaneous sign on one sample at the peak of the acceleration, world frame
  const DeltaGeometry geometry;
  const DeltaKinematics kin(geometry);
  EffectorEstimator est(config, geometry);
  double dot_sum = 0.0;
  for (int k = 0; k < 800; ++k) {
    const double t = 0.01 * k;
    Eigen::Vector3d q, q_dot;
    Joints(kin, m, t, false, &q, &q_dot);
    est.Update(q, q_dot, R);
    const Eigen::Vector3d a_W =
        R * (-m.amplitude * m.w() * m.w() * std::sin(m.w() * t) * m.direction);
    if (k >= 400) dot_sum += est.f_high().dot(a_W);
  }
  EXPECT_LT(dot_sum, 0.0);
}

TEST(EffectorEstimator, HighPassRemovesAConstantAcceleration) {
  // constant relative acceleration 0.03 m/s^2 along z for 1.5 s (travel 3.4 cm)
  const DeltaGeometry geometry;
  const DeltaKinematics kin(geometry);
  for (EffectorHighPass kind : {EffectorHighPass::kComplementary, EffectorHighPass::kButterworth}) {
    EffectorEstimatorConfig config;
    config.high_pass = kind;
    config.high_pass_cutoff_hz = 1.0;
    EffectorEstimator est(config, geometry);
    const Eigen::Vector3d a(0.0, 0.0, 0.03);
    const Eigen::Vector3d p0(0.0, 0.0, -0.16);
    for (int k = 0; k <= 150; ++k) {
      const double t = 0.01 * k;
      const Eigen::Vector3d q = kin.Inverse(p0 + 0.5 * t * t * a);
      est.Update(q, kin.JointVelocity(q, t * a), Eigen::Matrix3d::Identity());
    }
    const double f_const = config.payload_mass * a.norm();
    std::printf("after 1.5 s: |f_end| %.6f N (m a %.6f N), |f_high| %.2e N\n", est.f_end().norm(),
                f_const, est.f_high().norm());
    EXPECT_NEAR(est.f_end().z(), f_const, 1e-6 * f_const + 1e-9);
    EXPECT_LT(est.f_high().norm(), 0.01 * f_const);
    // the acceleration itself is exact for a constant acceleration (backward difference)
    EXPECT_LT((est.a_AE() - a).norm(), 1e-6);
  }
}

TEST(EffectorEstimator, MomentIsAboutTheArmBaseInTheWorld) {
  const DeltaGeometry geometry;
  const DeltaKinematics kin(geometry);
  EffectorEstimatorConfig config;
  config.high_pass_cutoff_hz = 0.5;
  EffectorEstimator est(config, geometry);
  const Motion m{Eigen::Vector3d(1, 0, 0), 0.02, 3.0};
  const Eigen::Matrix3d R = SomeAttitude();
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector3d q, q_dot;
    Joints(kin, m, 0.01 * k, false, &q, &q_dot);
    est.Update(q, q_dot, R);
  }
  EXPECT_LT((est.p_AE() - kin.Forward(kin.Inverse(m.p(1.99)))).norm(), 1e-12);
  const Eigen::Vector3d r_W = R * est.p_AE();
  EXPECT_LT((est.tau_high() - r_W.cross(est.f_high())).norm(), 1e-15);
  EXPECT_GT(est.tau_high().norm(), 1e-3 * 0.14 * est.f_high().norm());
  EXPECT_NEAR(est.tau_high().dot(r_W), 0.0, 1e-15);
  // f_end scales with the believed moving mass
  config.moving_mass = 0.2;  // payload 0.2 + 0.2: twice the force
  EffectorEstimator twice(config, geometry);
  EffectorEstimator once(EffectorEstimatorConfig{}, geometry);
  for (int k = 0; k < 50; ++k) {
    Eigen::Vector3d q, q_dot;
    Joints(kin, m, 0.01 * k, false, &q, &q_dot);
    twice.Update(q, q_dot, R);
    once.Update(q, q_dot, R);
  }
  EXPECT_LT((twice.f_end() - 2.0 * once.f_end()).norm(), 1e-12);
}

TEST(EffectorEstimator, HoldsAtAnUnreadableConfigurationAndResets) {
  const DeltaGeometry geometry;
  const DeltaKinematics kin(geometry);
  EffectorEstimator est(EffectorEstimatorConfig{}, geometry);
  const Eigen::Vector3d q = kin.Inverse(kCentre);
  est.Update(q, Eigen::Vector3d(0.5, -0.2, 0.1), Eigen::Matrix3d::Identity());
  EXPECT_TRUE(est.valid());
  const Eigen::Vector3d v = est.v_AE();
  // the arms cannot close at these angles: held, finite
  est.Update(Eigen::Vector3d(-3.0, 3.0, 0.0), Eigen::Vector3d::Ones(), Eigen::Matrix3d::Identity());
  EXPECT_FALSE(est.valid());
  EXPECT_EQ(est.v_AE(), v);
  EXPECT_TRUE(est.f_high().allFinite());
  EXPECT_TRUE(est.a_AE().allFinite());
  est.Update(q, Eigen::Vector3d::Constant(std::nan("")), Eigen::Matrix3d::Identity());
  EXPECT_FALSE(est.valid());
  EXPECT_TRUE(est.f_high().allFinite());
  // Reset: the first sample after it gives zero acceleration
  est.Reset();
  est.Update(q, Eigen::Vector3d(1.0, 1.0, 1.0), Eigen::Matrix3d::Identity());
  EXPECT_EQ(est.a_AE(), Eigen::Vector3d::Zero());
  EXPECT_EQ(est.f_high(), Eigen::Vector3d::Zero());
}

TEST(EffectorEstimator, ValidatesItsConfig) {
  EXPECT_NO_THROW(ValidateEffectorEstimatorConfig(EffectorEstimatorConfig{}));
  EffectorEstimatorConfig bad;
  bad.payload_mass = -0.1;
  EXPECT_THROW(ValidateEffectorEstimatorConfig(bad), std::invalid_argument);
  bad = EffectorEstimatorConfig{};
  bad.acceleration_cutoff_hz = 50.0;  // Nyquist at 100 Hz
  EXPECT_THROW(ValidateEffectorEstimatorConfig(bad), std::invalid_argument);
  bad = EffectorEstimatorConfig{};
  bad.high_pass_cutoff_hz = 0.0;
  EXPECT_THROW((EffectorEstimator{bad, DeltaGeometry{}}), std::invalid_argument);
  bad = EffectorEstimatorConfig{};
  bad.rate_hz = std::nan("");
  EXPECT_THROW(ValidateEffectorEstimatorConfig(bad), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::control
