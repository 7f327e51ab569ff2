#pragma once

#include <string>

#include "estimator/estimator_config.h"
#include "estimator/estimator_support.h"
#include "estimator/nav_state.h"
#include "estimator/state_estimator.h"

namespace deltabench::estimator {

/// A complementary filter, for comparison with the EKF. Attitude: gyro integration
/// corrected toward the pose attitude, with an integral gyro-bias estimate (Mahony form;
/// cf_attitude_gain, cf_gyro_bias_gain: with the defaults, 2 /s and 1 /s^2, a double pole
/// at 1 rad/s). Position and velocity: a third-order complementary filter of the
/// world-frame accelerometer (R_WB (f_B - b_a) - g z_W) and the pose position: the
/// position error corrects position (cf_position_gain), velocity (cf_velocity_gain) and,
/// rotated into B, the accelerometer bias (cf_accel_bias_gain); the defaults, 15 /s,
/// 75 /s^2 and 125 /s^3, place a triple pole at 5 rad/s. Without the bias term a constant
/// accelerometer bias b would leave a velocity offset cf_position_gain * b /
/// cf_velocity_gain (10 mm/s for 0.05 m/s^2).
///
/// The latency is compensated as in the EKF, with the same IMU buffer: each correction
/// is applied at the pose's stamp, to the filter state there, and the state is then
/// re-propagated through the buffered IMU samples to the newest one. A correction is
/// gain * dt * error, with dt the time since the previous pose capped at one nominal pose
/// period (so that a gap does not turn into an overshoot). No covariance is kept
/// (covariance_diag stays zero). Nothing allocates after construction.
class ComplementaryEstimator final : public StateEstimator {
 public:
  /// Throws std::invalid_argument for a config that Validate rejects.
  explicit ComplementaryEstimator(const EstimatorConfig& config);

  void Reset() override;
  void OnImu(const ImuInput& imu) override;
  void OnPose(const PoseInput& pose) override;
  [[nodiscard]] const StateEstimate& Estimate() const override { return estimate_; }
  [[nodiscard]] std::string name() const override { return "complementary"; }

 private:
  void ProcessPose(const PoseInput& pose);
  void Correct(const PoseInput& pose);
  void PublishEstimate();

  EstimatorConfig config_;
  FilterInputs inputs_;
  bool initialised_{false};
  NavState delayed_;
  NavState output_;
  double last_pose_stamp_{0.0};
  StateEstimate estimate_;
};

}  // namespace deltabench::estimator
