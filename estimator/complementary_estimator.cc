#include "estimator/complementary_estimator.h"

#include <algorithm>
#include <cmath>

namespace deltabench::estimator {
namespace {

std::size_t HistoryCapacity(const EstimatorConfig& config) {
  Validate(config);
  return static_cast<std::size_t>(std::ceil(config.fusion_horizon * config.imu_rate_hz * 1.25)) + 4;
}

bool Finite(const ImuInput& imu) {
  return std::isfinite(imu.stamp) && imu.specific_force_B.allFinite() && imu.omega_B.allFinite();
}

bool Finite(const PoseInput& pose) {
  return std::isfinite(pose.stamp) && pose.p_WB.allFinite() &&
         (!pose.has_attitude || pose.q_WB.coeffs().allFinite());
}

}  // namespace

ComplementaryEstimator::ComplementaryEstimator(const EstimatorConfig& config)
    : config_(config), history_(HistoryCapacity(config)) {
  Reset();
}

void ComplementaryEstimator::Reset() {
  history_.Clear();
  initialised_ = false;
  delayed_ = NavState();
  output_ = NavState();
  newest_imu_ = ImuInput();
  have_imu_ = false;
  pending_pose_ = PoseInput();
  have_pending_pose_ = false;
  last_pose_stamp_ = 0.0;
  estimate_ = StateEstimate();
}

void ComplementaryEstimator::OnImu(const ImuInput& imu) {
  if (!Finite(imu) || (have_imu_ && imu.stamp <= newest_imu_.stamp + kStampTolerance)) {
    return;
  }
  if (history_.full()) {
    if (initialised_) {
      history_.AdvanceTo(history_.front().stamp, config_.gravity, &delayed_);
    }
    if (history_.full()) {
      history_.PopFront();
    }
  }
  history_.Push(imu);
  newest_imu_ = imu;
  have_imu_ = true;
  if (initialised_) {
    StrapdownStep(imu, config_.gravity, &output_);
    if (imu.stamp - delayed_.t > config_.fusion_horizon) {
      // no pose for longer than the horizon: the delayed state coasts with the output
      history_.AdvanceTo(imu.stamp - config_.fusion_horizon, config_.gravity, &delayed_);
    }
  }
  if (have_pending_pose_ && pending_pose_.stamp <= imu.stamp + kStampTolerance) {
    have_pending_pose_ = false;
    ProcessPose(pending_pose_);
  }
  PublishEstimate();
}

void ComplementaryEstimator::OnPose(const PoseInput& pose) {
  if (!Finite(pose)) {
    return;
  }
  if (!have_imu_ || pose.stamp > newest_imu_.stamp + kStampTolerance) {
    pending_pose_ = pose;
    have_pending_pose_ = true;
    return;
  }
  ProcessPose(pose);
  PublishEstimate();
}

void ComplementaryEstimator::ProcessPose(const PoseInput& pose) {
  if (!initialised_) {
    delayed_ = NavState();
    delayed_.t = pose.stamp;
    if (history_.empty()) {
      delayed_.imu = newest_imu_;
      delayed_.imu.stamp = pose.stamp;
    } else {
      delayed_.imu = history_.DropThrough(pose.stamp);
    }
    delayed_.p_WB = pose.p_WB;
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
    history_.AdvanceTo(pose.stamp, config_.gravity, &delayed_);
    Correct(pose);
  }
  output_ = delayed_;
  history_.PropagateToNewest(config_.gravity, &output_);
}

bool ComplementaryEstimator::Start(const StartState& start) {
  const bool finite = std::isfinite(start.stamp) && start.p_WB.allFinite() &&
                      start.v_WB.allFinite() && start.q_WB.coeffs().allFinite() &&
                      start.q_WB.norm() > 0.5 && start.gyro_bias_B.allFinite() &&
                      start.accel_bias_B.allFinite();
  if (!have_imu_ || initialised_ || !finite) {
    return false;
  }
  delayed_ = NavState();
  delayed_.t = start.stamp;
  if (history_.empty()) {
    delayed_.imu = newest_imu_;
    delayed_.imu.stamp = start.stamp;
  } else {
    delayed_.imu = history_.DropThrough(start.stamp);
  }
  delayed_.p_WB = start.p_WB;
  delayed_.v_WB = start.v_WB;
  delayed_.q_WB = start.q_WB.normalized();
  delayed_.gyro_bias_B = start.gyro_bias_B;
  delayed_.accel_bias_B = start.accel_bias_B;
  UpdateWorldAcceleration(config_.gravity, &delayed_);
  // the first correction (the pose stamped at start.stamp) spans one nominal pose period
  last_pose_stamp_ = start.stamp - 1.0 / config_.pose_rate_hz;
  initialised_ = true;
  output_ = delayed_;
  history_.PropagateToNewest(config_.gravity, &output_);
  PublishEstimate();
  return true;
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
  estimate_.stamp = have_imu_ ? newest_imu_.stamp : -1.0;
  if (!initialised_) {
    estimate_.valid = false;
    estimate_.omega_B = newest_imu_.omega_B;
    return;
  }
  estimate_.p_WB = output_.p_WB;
  estimate_.v_WB = output_.v_WB;
  estimate_.q_WB = output_.q_WB;
  estimate_.omega_B = newest_imu_.omega_B - output_.gyro_bias_B;
  estimate_.gyro_bias_B = output_.gyro_bias_B;
  estimate_.accel_bias_B = output_.accel_bias_B;
  estimate_.valid = true;
}

}  // namespace deltabench::estimator
