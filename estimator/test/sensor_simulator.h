#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>

#include "estimator/state_estimator.h"
#include "estimator/test/truth_trajectory.h"
#include "common/random_stream.h"

namespace deltabench::estimator::test {

/// Sensor figures of the simulation; the noise defaults are those of physics/sensors.h.
struct SensorSimConfig {
  double physics_dt{0.001};               // s, tick
  double imu_rate_hz{500.0};              // Hz, at most the tick rate
  double gravity{9.81};                   // m/s^2
  double accel_noise_density{0.002};      // m/s^2/sqrt(Hz)
  double gyro_noise_density{3.0e-4};      // rad/s/sqrt(Hz)
  double accel_bias_random_walk{3.0e-4};  // m/s^3/sqrt(Hz)
  double gyro_bias_random_walk{2.0e-5};   // rad/s^2/sqrt(Hz)
  double accel_bias_initial_std{0.03};    // m/s^2
  double gyro_bias_initial_std{0.002};    // rad/s
  int mocap_period_ticks{10};             // ticks (100 Hz at 1 kHz)
  int mocap_latency_ticks{10};            // ticks, exposure to delivery
  double position_noise_std{3.0e-4};      // m
  double attitude_noise_std{0.002};       // rad
  /// exposures in [dropout_begin, dropout_end) are never delivered
  double dropout_begin{-1.0};  // s
  double dropout_end{-1.0};    // s
};

/// What arrived at one tick.
struct SensorTick {
  std::int64_t tick{0};
  double t{0.0};  ///< s
  bool has_imu{false};
  ImuInput imu;
  bool has_pose{false};
  PoseInput pose;  ///< with the differenced velocity of the mocap (has_velocity)
};

/// The sensor models of physics/sensors.h on a closed-form truth: an IMU that point-samples
/// f_B = R_WB^T (a_WB + g z_W) and omega_B with white noise (std density * sqrt(rate)),
/// random-walk biases (step sigma * sqrt(period) after each sample) and a turn-on bias;
/// a motion capture that exposes the pose every mocap_period_ticks with white position
/// noise (W) and a small body-axis rotation q * exp(sigma n), and delivers it
/// mocap_latency_ticks later. Draws come from RandomStream(seed, streams::kImu) and
/// (seed, streams::kMocap), as in the bench.
class SensorSimulator {
 public:
  SensorSimulator(const TruthTrajectory& truth, const SensorSimConfig& config, std::uint64_t seed);

  /// Advances one tick (the first call is tick 0) and returns what arrived.
  const SensorTick& Step();
  /// The truth at the current tick.
  [[nodiscard]] const TruthSample& truth() const { return truth_; }
  /// The biases in the last IMU sample.
  [[nodiscard]] const Eigen::Vector3d& accel_bias() const { return sample_accel_bias_; }
  [[nodiscard]] const Eigen::Vector3d& gyro_bias() const { return sample_gyro_bias_; }

 private:
  Eigen::Vector3d Draw3(RandomStream* stream, double sigma);
  bool ImuDue(std::int64_t tick) const;

  const TruthTrajectory& trajectory_;
  SensorSimConfig config_;
  RandomStream imu_stream_;
  RandomStream mocap_stream_;
  double accel_white_std_;
  double gyro_white_std_;
  double accel_walk_std_;
  double gyro_walk_std_;
  Eigen::Vector3d accel_bias_;
  Eigen::Vector3d gyro_bias_;
  Eigen::Vector3d sample_accel_bias_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d sample_gyro_bias_{Eigen::Vector3d::Zero()};
  bool have_previous_pose_{false};
  Eigen::Vector3d previous_p_WB_{Eigen::Vector3d::Zero()};
  std::deque<std::pair<std::int64_t, PoseInput>> in_flight_;
  std::int64_t next_tick_{0};
  TruthSample truth_;
  SensorTick out_;
};

}  // namespace deltabench::estimator::test
