#pragma once

#include "common/param_spec.h"

namespace deltabench::estimator {

/// Parameters of the state estimators. Noise defaults equal the sensor defaults of
/// physics/sensors.h (ImuConfig, MotionCaptureConfig), so a filter built with the defaults
/// is tuned to the simulated sensors. Each field maps to the configuration key
/// `estimator.<field>`.
struct EstimatorConfig {
  // sensors as the estimator models them
  double imu_rate_hz{400.0};              // Hz, nominal IMU rate; sizes the IMU buffer
  double pose_rate_hz{100.0};             // Hz, nominal motion-capture rate
  double pose_latency{0.01};              // s, longest expected pose latency (arrival - stamp)
  double gravity{9.81};                   // m/s^2, along -z_W
  double accel_noise_density{0.002};      // m/s^2/sqrt(Hz), accelerometer white noise
  double gyro_noise_density{3.0e-4};      // rad/s/sqrt(Hz), gyro white noise
  double accel_bias_random_walk{3.0e-4};  // m/s^3/sqrt(Hz), accelerometer bias drift
  double gyro_bias_random_walk{2.0e-5};   // rad/s^2/sqrt(Hz), gyro bias drift
  double position_noise_std{3.0e-4};      // m, pose position noise, each world axis
  double attitude_noise_std{0.002};       // rad, pose attitude noise, each body axis

  // ekf
  double fusion_horizon{0.1};           // s, how far the delayed filter may lag the newest IMU
  double prediction_period{0.01};       // s, longest covariance prediction step (~100 Hz)
  bool fuse_attitude{true};             // fuse the pose attitude (when the pose has one)
  double initial_position_std{3.0e-4};  // m, at the first pose, each axis
  double initial_velocity_std{0.5};     // m/s, at the first pose (velocity starts at 0)
  double initial_attitude_std{0.002};   // rad, at the first pose, each axis
  double accel_bias_initial_std{0.03};  // m/s^2, turn-on accelerometer bias, each axis
  double gyro_bias_initial_std{0.002};  // rad/s, turn-on gyro bias, each axis

  // complementary filter (corrections applied at each pose, at its stamp); the defaults
  // put the attitude loop's two poles at 1 rad/s and the position loop's three at 5 rad/s
  double cf_attitude_gain{2.0};      // 1/s, attitude correction toward the pose
  double cf_gyro_bias_gain{1.0};     // 1/s^2, gyro bias from the attitude error
  double cf_position_gain{15.0};     // 1/s, position correction toward the pose
  double cf_velocity_gain{75.0};     // 1/s^2, velocity from the position error
  double cf_accel_bias_gain{125.0};  // 1/s^3, accelerometer bias from the position error
};

/// Longest fusion horizon in IMU samples (fusion_horizon * imu_rate_hz): bounds the memory
/// of the IMU buffer (about 56 bytes a sample).
inline constexpr double kMaxHorizonSamples = 20000.0;

/// The keys of the estimator's model of the sensors (estimator.accel_noise_density, ...,
/// estimator.pose_latency), each with its unit, range and help (common/param_spec.h).
const params::SpecList<EstimatorConfig>& SensorModelSpecs();
/// The keys of the filters themselves (estimator.fusion_horizon, ..., the complementary
/// filter's gains).
const params::SpecList<EstimatorConfig>& FilterSpecs();

/// Throws std::invalid_argument naming the keys, for a value outside its key's range
/// (SensorModelSpecs, FilterSpecs), a rate or gravity (the fields no key sets) that is not
/// positive and finite, or fields that do not fit together (a pose latency plus a pose period
/// beyond the fusion horizon, a complementary gain that overshoots within one pose period, a
/// horizon beyond kMaxHorizonSamples).
void Validate(const EstimatorConfig& config);

}  // namespace deltabench::estimator
