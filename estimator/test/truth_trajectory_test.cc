#include "estimator/test/truth_trajectory.h"

#include <gtest/gtest.h>

#include "estimator/nav_state.h"

namespace deltabench::estimator::test {
namespace {

// the closed-form derivatives agree with central differences of the closed-form values
TEST(TruthTrajectoryTest, DerivativesMatchFiniteDifferences) {
  const TruthTrajectory truth(TrajectoryShape::Moving());
  const double h = 1e-4;
  double worst_v = 0.0;
  double worst_a = 0.0;
  double worst_omega = 0.0;
  for (double t = 0.3; t < 10.0; t += 0.7) {
    const TruthSample before = truth.At(t - h);
    const TruthSample now = truth.At(t);
    const TruthSample after = truth.At(t + h);
    worst_v = std::max(worst_v, ((after.p_WB - before.p_WB) / (2 * h) - now.v_WB).norm());
    worst_a = std::max(worst_a, ((after.v_WB - before.v_WB) / (2 * h) - now.a_WB).norm());
    const Eigen::Vector3d omega_fd = QuaternionLog(before.q_WB.conjugate() * after.q_WB) / (2 * h);
    worst_omega = std::max(worst_omega, (omega_fd - now.omega_B).norm());
  }
  std::cout << "truth: finite-difference mismatch v " << worst_v << " m/s, a " << worst_a
            << " m/s^2, omega " << worst_omega << " rad/s\n";
  EXPECT_LT(worst_v, 1e-6);
  EXPECT_LT(worst_a, 1e-6);
  EXPECT_LT(worst_omega, 1e-6);
}

TEST(TruthTrajectoryTest, MovingFigureHasTheSpeedItClaims) {
  const TruthTrajectory truth(TrajectoryShape::Moving());
  double sum = 0.0;
  int n = 0;
  for (double t = 0.0; t < 60.0; t += 0.01, ++n) {
    sum += truth.At(t).v_WB.squaredNorm();
  }
  const double rms = std::sqrt(sum / n);
  std::cout << "truth: RMS speed " << rms << " m/s\n";
  EXPECT_GT(rms, 1.35);
  EXPECT_LT(rms, 1.65);
}

}  // namespace
}  // namespace deltabench::estimator::test
