#include "control/ndob.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace deltabench::control {
namespace {

constexpr double kG = 9.81;

// what an ideal accelerometer reads on a point mass m_true under thrust T along z_B,
// gravity and an external force f (world): f_B = R^T (a + g z_W)
Eigen::Vector3d SpecificForce(double m_true, double thrust, const Eigen::Quaterniond& q_WB,
                              const Eigen::Vector3d& f_W) {
  const Eigen::Matrix3d R = q_WB.toRotationMatrix();
  const Eigen::Vector3d a_W = (thrust * R.col(2) + f_W) / m_true - kG * Eigen::Vector3d::UnitZ();
  return R.transpose() * (a_W + kG * Eigen::Vector3d::UnitZ());
}

Eigen::Quaterniond Tilted() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, 2.0, 0.5).normalized()));
}

TEST(Ndob, WorldAccelerationUsesEnuSpecificForce) {
  // level hover: the accelerometer reads +g along z_B, the world acceleration is zero
  EXPECT_LT(Ndob::WorldAcceleration({0.0, 0.0, kG}, Eigen::Matrix3d::Identity(), kG).norm(), 1e-15);
  // free fall: reads zero, a_W = -g z_W
  EXPECT_LT((Ndob::WorldAcceleration(Eigen::Vector3d::Zero(), Tilted().toRotationMatrix(), kG) -
             Eigen::Vector3d(0.0, 0.0, -kG))
                .norm(),
            1e-15);
  // tilted, accelerating: round trip through SpecificForce
  const Eigen::Vector3d f_B = SpecificForce(1.5, 20.0, Tilted(), {1.0, -2.0, 0.5});
  const Eigen::Matrix3d R = Tilted().toRotationMatrix();
  const Eigen::Vector3d a_expected =
      (20.0 * R.col(2) + Eigen::Vector3d(1.0, -2.0, 0.5)) / 1.5 - Eigen::Vector3d(0, 0, kG);
  EXPECT_LT((Ndob::WorldAcceleration(f_B, R, kG) - a_expected).norm(), 1e-13);
}

TEST(Ndob, ConvergesWithTimeConstantMassOverGain) {
  NdobConfig config;
  config.gain = 2.0;  // m/c = 0.691 s, so the 50 Hz smoothing (~4.5 ms lag) is small
  config.mass = 1.382;
  config.rate_hz = 500.0;
  Ndob ndob(config);
  const Eigen::Vector3d f(0.8, -0.5, 1.2);
  const double thrust = 15.0;
  const Eigen::Vector3d f_B = SpecificForce(config.mass, thrust, Tilted(), f);
  const double dt = 1.0 / config.rate_hz;
  const double tau = config.mass / config.gain;
  // time at which the projection on f reaches 63.2 % (1 - 1/e), raw and filtered
  const double level = 1.0 - std::exp(-1.0);
  double t_raw = -1.0;
  double t_filtered = -1.0;
  double prev_raw = 0.0;
  double prev_filtered = 0.0;
  const int steps = static_cast<int>(std::ceil(30.0 * tau / dt));
  for (int k = 1; k <= steps; ++k) {
    ndob.Update(f_B, Tilted(), thrust);
    const double raw = ndob.raw().dot(f) / f.squaredNorm();
    const double filtered = ndob.estimate().dot(f) / f.squaredNorm();
    if (t_raw < 0.0 && raw >= level) t_raw = dt * (k - 1 + (level - prev_raw) / (raw - prev_raw));
    if (t_filtered < 0.0 && filtered >= level) {
      t_filtered = dt * (k - 1 + (level - prev_filtered) / (filtered - prev_filtered));
    }
    prev_raw = raw;
    prev_filtered = filtered;
  }
  // discrete: t63 = -dt / ln(1 - lambda) ~ tau - dt/2; the filter adds its group delay
  EXPECT_NEAR(t_raw / tau, 1.0, 0.02);
  EXPECT_NEAR(t_filtered / tau, 1.0, 0.02);
  EXPECT_NEAR(t_raw, -dt / std::log(1.0 - ndob.update_factor()), dt);
  std::printf("t63 raw %.5f s, filtered %.5f s, m/c %.5f s\n", t_raw, t_filtered, tau);
  // steady state after 30 time constants: the force itself
  EXPECT_LT((ndob.raw() - f).norm(), 1e-9);
  EXPECT_LT((ndob.estimate() - f).norm(), 1e-9);
}

TEST(Ndob, MassBeliefErrorAppearsAsAForce) {
  NdobConfig config;
  config.gain = 30.0;  // fast, so 2000 samples settle
  config.mass = 1.382;
  const double m_true = 1.582;  // an unknown 200 g payload
  Ndob ndob(config);
  // hover: T = m_true g, level, no external force -> f_hat = -(m_t - m) g z_W = -1.962 N z
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d f_B = SpecificForce(m_true, m_true * kG, level, Eigen::Vector3d::Zero());
  for (int k = 0; k < 2000; ++k) ndob.Update(f_B, level, m_true * kG);
  EXPECT_LT((ndob.estimate() - Eigen::Vector3d(0.0, 0.0, -0.2 * kG)).norm(), 1e-9);
  // accelerating, tilted, with an external force: f_hat = f - (m_t - m)(a + g z_W)
  ndob.Reset();
  const Eigen::Vector3d f(0.3, 0.1, -0.4);
  const double thrust = 19.0;
  const Eigen::Quaterniond q = Tilted();
  const Eigen::Vector3d f_B2 = SpecificForce(m_true, thrust, q, f);
  const Eigen::Vector3d a_W =
      (thrust * q.toRotationMatrix().col(2) + f) / m_true - kG * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d expected =
      f - (m_true - config.mass) * (a_W + kG * Eigen::Vector3d::UnitZ());
  for (int k = 0; k < 2000; ++k) ndob.Update(f_B2, q, thrust);
  EXPECT_LT((ndob.estimate() - expected).norm(), 1e-9);
  // with the right belief it is the force alone
  config.mass = m_true;
  Ndob right(config);
  for (int k = 0; k < 2000; ++k) right.Update(f_B2, q, thrust);
  EXPECT_LT((right.estimate() - f).norm(), 1e-9);
}

TEST(Ndob, ResetSetsTheEstimate) {
  Ndob ndob(NdobConfig{});
  const Eigen::Vector3d f0(0.2, -0.1, 0.05);
  ndob.Reset(f0);
  EXPECT_EQ(ndob.estimate(), f0);
  EXPECT_EQ(ndob.raw(), f0);
  // a sample that the estimate explains exactly leaves it in place
  const Eigen::Vector3d f_B = SpecificForce(1.382, 14.0, Tilted(), f0);
  for (int k = 0; k < 10; ++k) ndob.Update(f_B, Tilted(), 14.0);
  EXPECT_LT((ndob.estimate() - f0).norm(), 1e-12);
  // after use, Reset() restores a fresh observer bit for bit
  for (int k = 0; k < 10; ++k) ndob.Update({0.1 * k, 0.0, 9.0}, Tilted(), 13.0);
  ndob.Reset();
  Ndob fresh(NdobConfig{});
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(ndob.Update({0.1 * k, 0.2, 9.5}, Tilted(), 13.0),
              fresh.Update({0.1 * k, 0.2, 9.5}, Tilted(), 13.0));
  }
}

TEST(Ndob, DiscreteUpdateStableBelowLambdaTwo) {
  // lambda = 1.9: the raw error alternates in sign and shrinks by 0.9 per sample
  NdobConfig config;
  config.mass = 1.0;
  config.rate_hz = 400.0;
  config.gain = 1.9 * 400.0;
  Ndob ndob(config);
  EXPECT_NEAR(ndob.update_factor(), 1.9, 1e-12);
  const Eigen::Vector3d f(1.0, 0.0, 0.0);
  const Eigen::Vector3d f_B = SpecificForce(1.0, 10.0, Eigen::Quaterniond::Identity(), f);
  ndob.Update(f_B, Eigen::Quaterniond::Identity(), 10.0);
  EXPECT_NEAR(ndob.raw().x(), 1.9, 1e-12);  // overshoot: error -0.9
  for (int k = 0; k < 400; ++k) ndob.Update(f_B, Eigen::Quaterniond::Identity(), 10.0);
  EXPECT_LT((ndob.raw() - f).norm(), 1e-15 + std::pow(0.9, 401));
  // lambda = 2 and above: rejected
  config.gain = 2.0 * 400.0;
  EXPECT_THROW(Ndob{config}, std::invalid_argument);
}

TEST(Ndob, ValidatesItsConfig) {
  NdobConfig config;
  EXPECT_NO_THROW(ValidateNdobConfig(config));
  config.rate_hz = 100.0;  // 50 Hz smoothing at 100 Hz: at Nyquist
  EXPECT_THROW(ValidateNdobConfig(config), std::invalid_argument);
  config.rate_hz = 400.0;
  EXPECT_NO_THROW(ValidateNdobConfig(config));
  for (double NdobConfig::*field :
       {&NdobConfig::gain, &NdobConfig::mass, &NdobConfig::rate_hz, &NdobConfig::cutoff_hz}) {
    NdobConfig bad;
    bad.*field = 0.0;
    EXPECT_THROW(ValidateNdobConfig(bad), std::invalid_argument);
    bad.*field = std::nan("");
    EXPECT_THROW(ValidateNdobConfig(bad), std::invalid_argument);
  }
  try {
    NdobConfig bad;
    bad.cutoff_hz = 300.0;
    ValidateNdobConfig(bad, "controller.ndob");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller.ndob.cutoff_hz"), std::string::npos);
  }
}

}  // namespace
}  // namespace deltabench::control
