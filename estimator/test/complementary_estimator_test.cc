#include "estimator/complementary_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "estimator/nav_state.h"
#include "estimator/test/sensor_simulator.h"
#include "estimator/test/truth_trajectory.h"

namespace deltabench::estimator::test {
namespace {

struct Errors {
  // RMS over the window, and worst (norms over the three axes)
  double position{0.0};   // m
  double velocity{0.0};   // m/s
  double attitude{0.0};   // rad
  double gyro_bias{0.0};  // rad/s
  double worst_position{0.0};
  double worst_attitude{0.0};
  double worst_gyro_bias{0.0};
};

// errors over [from, duration] of the complementary filter on `shape`
Errors Measure(const TrajectoryShape& shape, double from, double duration, int latency_ticks,
               std::uint64_t seed) {
  const TruthTrajectory truth(shape);
  SensorSimConfig sensors;
  sensors.mocap_latency_ticks = latency_ticks;
  EstimatorConfig config;
  config.imu_rate_hz = sensors.imu_rate_hz;
  config.pose_latency = latency_ticks * sensors.physics_dt;
  ComplementaryEstimator cf(config);
  SensorSimulator sim(truth, sensors, seed);
  Errors sq;
  int n = 0;
  for (int k = 0; k <= static_cast<int>(std::lround(duration / sensors.physics_dt)); ++k) {
    const SensorTick& tick = sim.Step();
    if (tick.has_imu) {
      cf.OnImu(tick.imu);
    }
    if (tick.has_pose) {
      cf.OnPose(tick.pose);
    }
    // compare at the IMU ticks, where the estimate is of now
    if (tick.t < from || !tick.has_imu) {
      continue;
    }
    const StateEstimate& e = cf.Estimate();
    if (tick.t > 0.05) {
      EXPECT_TRUE(e.valid) << tick.t;
    }
    if (!e.valid) {
      continue;
    }
    const double position = (e.p_WB - sim.truth().p_WB).norm();
    const double attitude = QuaternionLog(sim.truth().q_WB.conjugate() * e.q_WB).norm();
    const double gyro_bias = (e.gyro_bias_B - sim.gyro_bias()).norm();
    sq.position += position * position;
    sq.velocity += (e.v_WB - sim.truth().v_WB).squaredNorm();
    sq.attitude += attitude * attitude;
    sq.gyro_bias += gyro_bias * gyro_bias;
    sq.worst_position = std::max(sq.worst_position, position);
    sq.worst_attitude = std::max(sq.worst_attitude, attitude);
    sq.worst_gyro_bias = std::max(sq.worst_gyro_bias, gyro_bias);
    ++n;
  }
  Errors rms = sq;
  rms.position = std::sqrt(sq.position / n);
  rms.velocity = std::sqrt(sq.velocity / n);
  rms.attitude = std::sqrt(sq.attitude / n);
  rms.gyro_bias = std::sqrt(sq.gyro_bias / n);
  return rms;
}

void Print(const char* what, const Errors& e) {
  std::cout << what << ": RMS position error " << e.position * 1e3 << " mm (worst "
            << e.worst_position * 1e3 << "), velocity " << e.velocity * 1e3 << " mm/s, attitude "
            << e.attitude * 1e3 << " mrad (worst " << e.worst_attitude * 1e3 << "), gyro bias "
            << e.gyro_bias * 1e3 << " mrad/s (worst " << e.worst_gyro_bias * 1e3 << ")\n";
}

TEST(ComplementaryEstimatorTest, ConvergesOnAStaticVehicle) {
  const Errors late = Measure(TrajectoryShape::Static(), 8.0, 12.0, 10, 11);
  const Errors early = Measure(TrajectoryShape::Static(), 0.0, 2.0, 10, 11);
  Print("complementary, static, 0-2 s", early);
  Print("complementary, static, 8-12 s", late);
  EXPECT_LT(late.position, 0.5e-3);
  EXPECT_LT(late.velocity, 4e-3);
  EXPECT_LT(late.attitude, 1e-3);
  EXPECT_LT(late.gyro_bias, 0.6e-3);
  EXPECT_LT(late.worst_attitude, 2e-3);
  // it did have something to converge from: the turn-on gyro bias is ~3.5 mrad/s (norm)
  EXPECT_GT(early.gyro_bias, 2.0 * late.gyro_bias);
  EXPECT_GT(early.worst_gyro_bias, 2.5e-3);
}

TEST(ComplementaryEstimatorTest, TracksTheMovingFigureWithLatency) {
  const Errors at50 = Measure(TrajectoryShape::Moving(), 2.0, 8.0, 50, 12);
  Print("complementary, moving, 50 ms latency, 2-8 s", at50);
  // the raw pose lags ~80 mm RMS at 1.5 m/s and 50 ms
  EXPECT_LT(at50.position, 2e-3);
  EXPECT_LT(at50.worst_position, 5e-3);
  EXPECT_LT(at50.attitude, 1e-3);
}

}  // namespace
}  // namespace deltabench::estimator::test
