#include "estimator/complementary_estimator.h"

#include <algorithm>

#include "estimator/estimator_support.h"

namespace deltabench::estimator {

ComplementaryEstimator::ComplementaryEstimator(const EstimatorConfig& config)
    : config_(config), inputs_(config) {
  Reset();
}

void ComplementaryEstimator::Reset() {
  inputs_.Clear();
  initialised_ = false;
  delayed_ = NavState();
  output_ = NavState();
  last_pose_stamp_ = 0.0;
  estimate_ = StateEstimate();
}

void ComplementaryEstimator::OnImu(const ImuInput& imu) {
  if (!inputs_.Accepts(imu)) {
    return;
  }
  ImuHistory& history = inputs_.history();
  if (initialised_ && history.full()) {
    history.AdvanceTo(history.front().stamp, config_.gravity, &delayed_);
  }
  inputs_.Push(imu);
  if (initialised_) {
    StrapdownStep(imu, config_.gravity, &output_);
    if (imu.stamp - delayed_.t > config_.fusion_horizon) {
      // no pose for longer than the horizon: the delayed state coasts with the output
      history.AdvanceTo(imu.stamp - config_.fusion_horizon, config_.gravity, &delayed_);
    }
  }
  if (const PoseInput* due = inputs_.TakeDuePose()) {
    ProcessPose(*due);
  }
  PublishEstimate();
}

void ComplementaryEstimator::OnPose(const PoseInput& pose) {
  if (!Finite(pose) || inputs_.Defer(pose)) {
    return;
  }
  ProcessPose(pose);
  PublishEstimate();
}

void ComplementaryEstimator::ProcessPose(const PoseInput& pose) {
  if (!initialised_) {
    delayed_ = inputs_.StateAtFirstPose(pose);
    if (pose.has_attitude) {
      delayed_.q_WB = pose.q_WB.normalized();
    } else {
      // tilt from the accelerometer (vehicle at rest), yaw 0
      delayed_.q_WB = Eigen::Quaterniond::FromTwoVectors(delayed_.imu.specific_force_B,
                                                         Eigen::Vector3d::UnitZ());
    }
    UpdateWorldAcceleration(config_.gravity, &delayed_);
    last_pose_stamp_ = pose.stamp;
    initialised_ = true;
  } else {
    if (pose.stamp < delayed_.t - kStampTolerance ||
        pose.stamp <= last_pose_stamp_ + kStampTolerance) {
      return;  // too late, or already used
    }
    inputs_.history().AdvanceTo(pose.stamp, config_.gravity, &delayed_);
    Correct(pose);
  }
  output_ = delayed_;
  inputs_.history().PropagateToNewest(config_.gravity, &output_);
}

void ComplementaryEstimator::Correct(const PoseInput& pose) {
  const double dt = std::min(pose.stamp - last_pose_stamp_, 1.0 / config_.pose_rate_hz);
  last_pose_stamp_ = pose.stamp;
  const Eigen::Vector3d e_p = pose.p_WB - delayed_.p_WB;
  delayed_.p_WB += (config_.cf_position_gain * dt) * e_p;
  delayed_.v_WB += (config_.cf_velocity_gain * dt) * e_p;
  // a position that runs ahead of the poses means the accelerometer reads high
  delayed_.accel_bias_B -= (config_.cf_accel_bias_gain * dt) * (delayed_.q_WB.conjugate() * e_p);
  if (pose.has_attitude) {
    const Eigen::Vector3d e_theta =
        QuaternionLog(delayed_.q_WB.conjugate() * pose.q_WB.normalized());
    delayed_.q_WB =
        (delayed_.q_WB * QuaternionExp((config_.cf_attitude_gain * dt) * e_theta)).normalized();
    delayed_.gyro_bias_B -= (config_.cf_gyro_bias_gain * dt) * e_theta;
  }
  UpdateWorldAcceleration(config_.gravity, &delayed_);
}

void ComplementaryEstimator::PublishEstimate() {
  PublishOutput(output_, inputs_, initialised_, &estimate_);
  if (initialised_) {
    estimate_.gyro_bias_B = output_.gyro_bias_B;
    estimate_.accel_bias_B = output_.accel_bias_B;
  }
}

}  // namespace deltabench::estimator
