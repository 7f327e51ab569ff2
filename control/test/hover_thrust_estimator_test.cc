// The hover-thrust estimator on its own: convergence from PX4's default guess, the gate,
// the validity, the recovery after a step in the hover thrust, the converged start.

#include "control/hover_thrust_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace deltabench::control {
namespace {

constexpr double kG = 9.81;
constexpr double kDt = 0.01;  // 100 Hz

// The vertical acceleration a vehicle of hover thrust h_true shows under thrust T_z, with
// white noise of `sigma` [m/s^2].
double Measure(double h_true, double thrust_z, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return kG * (thrust_z / h_true - 1.0) + sigma * n(rng);
}

TEST(HoverThrustEstimatorTest, ConvergesToTheTrueHoverThrust) {
  HoverThrustEstimator hte(HoverThrustEstimatorConfig{}, 0.5, kG);
  EXPECT_FALSE(hte.valid());
  std::mt19937_64 rng(3);
  const double h_true = 0.62;
  double valid_at = -1.0;
  for (int k = 0; k < 3000; ++k) {  // 30 s; the thrust wanders about hover as in flight
    const double thrust_z = h_true + 0.05 * std::sin(0.01 * k * 3.0);
    hte.Update(Measure(h_true, thrust_z, 0.3, rng), thrust_z, 0.0, 0.0, kDt);
    if (valid_at < 0.0 && hte.valid()) valid_at = 0.01 * (k + 1);
  }
  std::cout << "measured: estimate " << hte.hover_thrust() << " (true " << h_true
            << "), valid after " << valid_at << " s\n";
  EXPECT_NEAR(hte.hover_thrust(), h_true, 0.003);
  EXPECT_TRUE(hte.valid());
  EXPECT_GE(valid_at, 2.0);  // valid only after the variance has stayed small for 2 s
  EXPECT_LT(valid_at, 4.0);
}

TEST(HoverThrustEstimatorTest, GatesAnOutlierAndRecoversFromAStep) {
  HoverThrustEstimator hte(HoverThrustEstimatorConfig{}, 0.5, kG);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 2000; ++k) hte.Update(Measure(0.5, 0.5, 0.2, rng), 0.5, 0.0, 0.0, kDt);
  const double before = hte.hover_thrust();
  hte.Update(30.0, 0.5, 0.0, 0.0, kDt);  // a knock: 3 g
  EXPECT_NEAR(hte.hover_thrust(), before, 1e-4);
  // a payload picked up: the hover thrust steps to 0.6; the samples still pass the gate, and
  // the converged filter follows at its steady gain (about 14 s time constant at 100 Hz)
  for (int k = 0; k < 6000; ++k) hte.Update(Measure(0.6, 0.6, 0.2, rng), 0.6, 0.0, 0.0, kDt);
  EXPECT_NEAR(hte.hover_thrust(), 0.6, 0.005);
  // the estimate stays in h0 +- thrust_range
  for (int k = 0; k < 3000; ++k) hte.Update(Measure(0.85, 0.85, 0.2, rng), 0.85, 0.0, 0.0, kDt);
  EXPECT_LE(hte.hover_thrust(), 0.7 + 1e-12);
}

TEST(HoverThrustEstimatorTest, FastFlightCountsLess) {
  // the same biased samples move the estimate less above the speed thresholds
  HoverThrustEstimator slow(HoverThrustEstimatorConfig{}, 0.5, kG);
  HoverThrustEstimator fast(HoverThrustEstimatorConfig{}, 0.5, kG);
  for (int k = 0; k < 50; ++k) {
    slow.Update(1.0, 0.5, 0.0, 0.0, kDt);
    fast.Update(1.0, 0.5, 14.0, 5.0, kDt);
  }
  EXPECT_LT(slow.hover_thrust(), fast.hover_thrust());
}

TEST(HoverThrustEstimatorTest, ConvergedStartIsValidAtOnce) {
  HoverThrustEstimator hte(HoverThrustEstimatorConfig{}, 0.5, kG);
  hte.ResetConverged(0.57, kDt);
  EXPECT_TRUE(hte.valid());
  EXPECT_DOUBLE_EQ(hte.hover_thrust(), 0.57);
  EXPECT_LT(hte.variance(), 1e-4);
  hte.Update(0.0, 0.57, 0.0, 0.0, kDt);  // a consistent sample changes nothing
  EXPECT_DOUBLE_EQ(hte.hover_thrust(), 0.57);
  hte.Reset();
  EXPECT_FALSE(hte.valid());
  EXPECT_DOUBLE_EQ(hte.hover_thrust(), 0.5);
}

TEST(HoverThrustEstimatorTest, RejectsBadParameters) {
  HoverThrustEstimatorConfig bad;
  bad.acc_gate = 0.5;
  EXPECT_THROW(HoverThrustEstimator(bad, 0.5, kG), std::invalid_argument);
  EXPECT_THROW(HoverThrustEstimator(HoverThrustEstimatorConfig{}, 1.2, kG), std::invalid_argument);
  try {
    ValidateHoverThrustEstimatorConfig(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("px4.hte.acc_gate"), std::string::npos);
  }
}

}  // namespace
}  // namespace deltabench::control
