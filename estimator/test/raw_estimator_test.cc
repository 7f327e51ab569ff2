#include "estimator/raw_estimator.h"

#include <gtest/gtest.h>

#include "estimator/test/sensor_simulator.h"
#include "estimator/test/truth_trajectory.h"

namespace deltabench::estimator::test {
namespace {

// bit-for-bit: what the bench reads today from the mocap sample and the gyro
TEST(RawEstimatorTest, PassesTheSamplesThroughUnchanged) {
  const TruthTrajectory truth(TrajectoryShape::Moving());
  SensorSimulator sim(truth, SensorSimConfig(), 2);
  RawEstimator raw;
  EXPECT_FALSE(raw.Estimate().valid);
  int poses = 0;
  for (int k = 0; k < 2000; ++k) {
    const SensorTick& tick = sim.Step();
    if (tick.has_imu) {
      raw.OnImu(tick.imu);
      ASSERT_EQ(raw.Estimate().omega_B, tick.imu.omega_B);
    }
    if (tick.has_pose) {
      raw.OnPose(tick.pose);
      ++poses;
      const StateEstimate& e = raw.Estimate();
      ASSERT_TRUE(e.valid);
      ASSERT_EQ(e.stamp, tick.pose.stamp);
      ASSERT_EQ(e.p_WB, tick.pose.p_WB);
      ASSERT_EQ(e.q_WB.coeffs(), tick.pose.q_WB.coeffs());
      ASSERT_EQ(e.v_WB, tick.pose.v_WB);
      ASSERT_EQ(e.accel_bias_B, Eigen::Vector3d::Zero());
      ASSERT_EQ(e.covariance_diag, (Eigen::Matrix<double, 15, 1>::Zero()));
    }
  }
  EXPECT_EQ(poses, 199);  // exposures 0..1.98 s delivered 10 ms later
}

TEST(RawEstimatorTest, DifferencesPositionsWithoutAStreamedVelocity) {
  RawEstimator raw;
  PoseInput pose;
  pose.stamp = 0.10;
  pose.p_WB = Eigen::Vector3d(1.0, 2.0, 3.0);
  pose.has_attitude = false;
  raw.OnPose(pose);
  EXPECT_EQ(raw.Estimate().v_WB, Eigen::Vector3d::Zero());
  EXPECT_EQ(raw.Estimate().q_WB.coeffs(), Eigen::Quaterniond::Identity().coeffs());
  pose.stamp = 0.12;
  pose.p_WB = Eigen::Vector3d(1.02, 2.0, 2.99);
  raw.OnPose(pose);
  EXPECT_NEAR(raw.Estimate().v_WB.x(), 1.0, 1e-9);
  EXPECT_NEAR(raw.Estimate().v_WB.z(), -0.5, 1e-9);
  raw.Reset();
  EXPECT_FALSE(raw.Estimate().valid);
  EXPECT_EQ(raw.Estimate().stamp, -1.0);
}

}  // namespace
}  // namespace deltabench::estimator::test
