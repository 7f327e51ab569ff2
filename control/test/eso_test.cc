#include "control/eso.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <cstdio>
#include <stdexcept>

#include "control/test/config_checks.h"

namespace deltabench::control {
namespace {

// continuous-time disturbance error after an initial error (or a step) in d, observer
// poles (s + w0)^3: e_d(t) / e_d(0) = e^{-x} (1 + x + x^2 / 2), x = w0 t
double ContinuousDisturbanceError(double x) { return std::exp(-x) * (1.0 + x + 0.5 * x * x); }

// x at which ContinuousDisturbanceError(x) = level (it decreases monotonically)
double ContinuousTime(double level) {
  double lo = 0.0;
  double hi = 100.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ContinuousDisturbanceError(mid) > level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// exact sampled double integrator with a constant disturbance and a held input
struct Plant {
  Eigen::Vector3d p{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v{Eigen::Vector3d::Zero()};
  void Step(const Eigen::Vector3d& acceleration, double dt) {
    p += dt * v + 0.5 * dt * dt * acceleration;
    v += dt * acceleration;
  }
};

Eigen::Vector3d Command(int k) {
  return {0.5 * std::sin(0.07 * k), -0.3 * std::cos(0.05 * k), 0.2 * std::sin(0.11 * k)};
}

TEST(Eso, ConvergesOnADoubleIntegratorWithConstantDisturbance) {
  EsoConfig config;
  config.bandwidth = 10.0;
  config.rate_hz = 100.0;
  config.b0 = 1.0;
  Eso eso(config);
  const double dt = 1.0 / config.rate_hz;
  const Eigen::Vector3d d(0.7, -0.3, 1.2);
  Plant plant;
  plant.p = Eigen::Vector3d(1.0, 2.0, 3.0);
  eso.Reset(plant.p);
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  const int k5 = static_cast<int>(std::lround(5.0 / config.bandwidth / dt));    // 50
  const int k85 = static_cast<int>(std::lround(8.5 / config.bandwidth / dt));   // 85
  const int k20 = static_cast<int>(std::lround(20.0 / config.bandwidth / dt));  // 200
  const int k40 = static_cast<int>(std::lround(40.0 / config.bandwidth / dt));  // 400
  for (int k = 1; k <= k40; ++k) {
    plant.Step(config.b0 * u + d, dt);
    eso.Update(plant.p, u);
    u = Command(k);  // the next interval's input
    const double rel = (eso.disturbance() - d).norm() / d.norm();
    if (k == k5) {
      // continuous: 18.5 e^-5 = 12.47 %; the sampled observer within 1.5 points
      std::printf("d error at 5/w0: %.4f (continuous %.4f)\n", rel,
                  ContinuousDisturbanceError(5.0));
      EXPECT_NEAR(rel, ContinuousDisturbanceError(5.0), 0.015);
    }
    if (k == k85) {
      std::printf("d error at 8.5/w0: %.5f (continuous %.5f)\n", rel,
                  ContinuousDisturbanceError(8.5));
      EXPECT_LT(rel, 0.01);
    }
    if (k == k20) {
      EXPECT_LT(rel, 1e-5);
    }
  }
  EXPECT_LT((eso.disturbance() - d).norm(), 1e-11);
  EXPECT_LT((eso.position() - plant.p).norm(), 1e-11);
  EXPECT_LT((eso.velocity() - plant.v).norm(), 1e-11);
}

TEST(Eso, BandwidthSetsTheStepResponseTime) {
  // a step in the disturbance after convergence: time to absorb half of it, vs the
  // continuous (s + w0)^3 observer, x50 = 2.674 / w0
  const double x50 = ContinuousTime(0.5);
  EXPECT_NEAR(x50, 2.674, 1e-3);
  for (double w0 : {5.0, 20.0}) {
    EsoConfig config;
    config.bandwidth = w0;
    config.rate_hz = 200.0;
    Eso eso(config);
    const double dt = 1.0 / config.rate_hz;
    Plant plant;
    const Eigen::Vector3d step(0.0, 0.0, 1.0);
    double prev = 0.0;
    double t50 = -1.0;
    for (int k = 1; k <= 4000 && t50 < 0.0; ++k) {
      plant.Step(step, dt);
      eso.Update(plant.p, Eigen::Vector3d::Zero());
      const double now = eso.disturbance().z();
      if (now >= 0.5) t50 = dt * (k - 1 + (0.5 - prev) / (now - prev));
      prev = now;
    }
    std::printf("w0 %.1f: t50 %.5f s, continuous %.5f s\n", w0, t50, x50 / w0);
    EXPECT_NEAR(t50 * w0 / x50, 1.0, 0.03);
  }
}

TEST(Eso, DiscreteGainsPlaceThePolesAtTheImageOfMinusOmega) {
  for (double w0t : {0.001, 0.1, 1.0, 3.0}) {
    EsoConfig config;
    config.rate_hz = 100.0;
    config.bandwidth = w0t * config.rate_hz;
    Eso eso(config);
    const double p = std::exp(-w0t);
    const Eigen::Matrix3d m = eso.ErrorDynamics();
    // characteristic polynomial (z - p)^3
    const double minors = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) + m(0, 0) * m(2, 2) -
                          m(0, 2) * m(2, 0) + m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
    EXPECT_NEAR(m.trace(), 3.0 * p, 1e-10);
    EXPECT_NEAR(minors, 3.0 * p * p, 1e-10);
    EXPECT_NEAR(m.determinant(), p * p * p, 1e-10);
    // spectral radius < 1 (a triple root: coefficient rounding delta spreads the
    // eigenvalues by ~delta^(1/3), here < 1e-3)
    const Eigen::VectorXcd eig = m.eigenvalues();
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(std::abs(eig(i)), p, 1e-3);
      EXPECT_LT(std::abs(eig(i)), 1.0);
    }
  }
  // w0 T -> 0: L / T -> (3 w0, 3 w0^2, w0^3)
  EsoConfig config;
  config.rate_hz = 10000.0;
  config.bandwidth = 10.0;
  const Eigen::Vector3d l = Eso(config).gains() * config.rate_hz;
  EXPECT_NEAR(l(0) / 30.0, 1.0, 0.01);
  EXPECT_NEAR(l(1) / 300.0, 1.0, 0.01);
  EXPECT_NEAR(l(2) / 1000.0, 1.0, 0.01);
  std::printf("L/T at w0 T = 1e-3: %.4f %.3f %.2f\n", l(0), l(1), l(2));
}

TEST(Eso, InputGainScalesTheInput) {
  // with b0 = 2 and the plant driven by 2 u, the disturbance estimate stays at zero
  EsoConfig config;
  config.b0 = 2.0;
  Eso eso(config);
  Plant plant;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (int k = 1; k <= 300; ++k) {
    plant.Step(2.0 * u, 0.01);
    eso.Update(plant.p, u);
    u = Command(k);
  }
  EXPECT_LT(eso.disturbance().norm(), 1e-10);
  EXPECT_LT((eso.velocity() - plant.v).norm(), 1e-12);
}

TEST(Eso, ResetRestoresAFreshObserver) {
  Eso eso(EsoConfig{});
  for (int k = 0; k < 50; ++k) eso.Update(Eigen::Vector3d::Constant(0.01 * k * k), Command(k));
  eso.Reset(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(eso.position(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(eso.velocity(), Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(eso.disturbance(), Eigen::Vector3d(0, 0, 0.5));
  eso.Reset();
  Eso fresh(EsoConfig{});
  for (int k = 0; k < 20; ++k) {
    eso.Update(Eigen::Vector3d::Constant(0.02 * k), Command(k));
    fresh.Update(Eigen::Vector3d::Constant(0.02 * k), Command(k));
  }
  EXPECT_EQ(eso.position(), fresh.position());
  EXPECT_EQ(eso.disturbance(), fresh.disturbance());
}

TEST(Eso, ValidatesItsConfig) {
  EXPECT_NO_THROW(ValidateEsoConfig(EsoConfig{}));
  test::ExpectEachChangeRejected<EsoConfig>(
      [](const EsoConfig& c) { ValidateEsoConfig(c); },
      {[](EsoConfig& c) { c.bandwidth = 0.0; }, [](EsoConfig& c) { c.rate_hz = -1.0; },
       [](EsoConfig& c) { c.b0 = 0.0; }});
  EsoConfig bad;
  bad.bandwidth = 320.0;  // > pi * 100 Hz
  EXPECT_THROW(Eso{bad}, std::invalid_argument);
  bad.bandwidth = std::nan("");
  EXPECT_THROW(ValidateEsoConfig(bad, "controller.eso"), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::control
