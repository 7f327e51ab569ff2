#include "estimator/ekf_estimator.h"

#include <algorithm>
#include <cmath>

#include "estimator/estimator_support.h"

namespace deltabench::estimator {
namespace {

// rad, yaw std when the first pose has no attitude (yaw starts at 0)
constexpr double kUnknownYawStd = 1.0;
// rad: below this attitude correction the reset Jacobian I - [dtheta / 2]x differs from
// I by less than 5e-4, far below what the covariance's own approximations allow; it is
// skipped (it would be a tenth of the fusion's cost at every pose)
constexpr double kResetJacobianAngle = 1e-3;

// the tilt that turns the measured specific force onto z_W (vehicle at rest); no yaw
Eigen::Quaterniond TiltFromAccelerometer(const Eigen::Vector3d& f_B) {
  if (f_B.norm() < 1e-6) {
    return Eigen::Quaterniond::Identity();
  }
  return Eigen::Quaterniond::FromTwoVectors(f_B, Eigen::Vector3d::UnitZ());
}

}  // namespace

EkfEstimator::EkfEstimator(const EstimatorConfig& config) : config_(config), inputs_(config) {
  noise_.accel = config.accel_noise_density * config.accel_noise_density;
  noise_.gyro = config.gyro_noise_density * config.gyro_noise_density;
  noise_.accel_bias = config.accel_bias_random_walk * config.accel_bias_random_walk;
  noise_.gyro_bias = config.gyro_bias_random_walk * config.gyro_bias_random_walk;
  Reset();
}

void EkfEstimator::Reset() {
  inputs_.Clear();
  initialised_ = false;
  delayed_ = NavState();
  output_ = NavState();
  P_.SetDiagonal(ErrorCovariance::Vector15::Zero());
  last_fused_stamp_ = 0.0;
  estimate_ = StateEstimate();
  diagnostics_ = Diagnostics();
}

void EkfEstimator::Restart() {
  ++diagnostics_.restarts;
  initialised_ = false;
  estimate_.valid = false;
}

void EkfEstimator::OnImu(const ImuInput& imu) {
  if (!inputs_.Accepts(imu)) {
    ++diagnostics_.rejected_inputs;
    return;
  }
  if (initialised_ && inputs_.history().full()) {
    // a faster IMU than nominal: advance to the oldest sample to make room
    ++diagnostics_.forced_advances;
    AdvanceDelayed(inputs_.history().front().stamp);
    PublishFilterState();
  }
  inputs_.Push(imu);

  if (initialised_) {
    StrapdownStep(imu, config_.gravity, &output_);
    // no pose for longer than the horizon: the delayed filter coasts on the IMU
    if (imu.stamp - delayed_.t > config_.fusion_horizon) {
      while (imu.stamp - delayed_.t > config_.fusion_horizon) {
        const double before = delayed_.t;
        AdvanceDelayed(std::min(delayed_.t + config_.prediction_period, imu.stamp));
        if (!(delayed_.t > before)) {
          break;
        }
      }
      PublishFilterState();
    }
  }
  if (const PoseInput* due = inputs_.TakeDuePose()) {
    ProcessPose(*due);
  }
  PublishEstimate();
}

void EkfEstimator::OnPose(const PoseInput& pose) {
  if (!Finite(pose)) {
    ++diagnostics_.rejected_inputs;
    return;
  }
  const bool another_waits = inputs_.pose_waiting();
  if (inputs_.Defer(pose)) {
    // the IMU has not reached the pose's stamp yet
    if (another_waits) {
      ++diagnostics_.replaced_poses;
    }
    return;
  }
  ProcessPose(pose);
  PublishEstimate();
}

void EkfEstimator::ProcessPose(const PoseInput& pose) {
  if (!initialised_) {
    Initialise(pose);
    PublishFilterState();
    return;
  }
  if (pose.stamp < delayed_.t - kStampTolerance ||
      pose.stamp <= last_fused_stamp_ + kStampTolerance) {
    ++diagnostics_.late_poses;
    return;
  }
  AdvanceDelayed(pose.stamp);
  last_fused_stamp_ = pose.stamp;
  Fuse(pose);
  if (!initialised_) {
    return;  // the fusion found the filter unhealthy
  }
  Repropagate();
  PublishFilterState();
}

void EkfEstimator::Initialise(const PoseInput& pose) {
  delayed_ = inputs_.StateAtFirstPose(pose);
  const bool with_attitude = pose.has_attitude && config_.fuse_attitude;
  delayed_.q_WB =
      with_attitude ? pose.q_WB.normalized() : TiltFromAccelerometer(delayed_.imu.specific_force_B);
  UpdateWorldAcceleration(config_.gravity, &delayed_);

  ErrorCovariance::Vector15 variances;
  // without attitude the tilt is as good as the accelerometer bias allows
  const double attitude_std =
      with_attitude ? config_.initial_attitude_std
                    : std::hypot(config_.initial_attitude_std,
                                 config_.accel_bias_initial_std / std::max(config_.gravity, 1.0));
  variances.segment<3>(ErrorCovariance::kPosition)
      .setConstant(config_.initial_position_std * config_.initial_position_std);
  variances.segment<3>(ErrorCovariance::kVelocity)
      .setConstant(config_.initial_velocity_std * config_.initial_velocity_std);
  variances.segment<3>(ErrorCovariance::kAttitude).setConstant(attitude_std * attitude_std);
  if (!with_attitude) {
    variances(ErrorCovariance::kAttitude + 2) = kUnknownYawStd * kUnknownYawStd;
  }
  variances.segment<3>(ErrorCovariance::kGyroBias)
      .setConstant(config_.gyro_bias_initial_std * config_.gyro_bias_initial_std);
  variances.segment<3>(ErrorCovariance::kAccelBias)
      .setConstant(config_.accel_bias_initial_std * config_.accel_bias_initial_std);
  P_.SetDiagonal(variances);
  last_fused_stamp_ = pose.stamp;
  initialised_ = true;
  Repropagate();
}

void EkfEstimator::AdvanceDelayed(double t) {
  const double span = t - delayed_.t;
  if (span <= kStampTolerance) {
    return;
  }
  // equal covariance steps of at most prediction_period
  const double steps = std::max(1.0, std::ceil(span / config_.prediction_period - 1e-6));
  const int n = static_cast<int>(steps);
  const double t0 = delayed_.t;
  for (int i = 1; i <= n; ++i) {
    const double t_i = i == n ? t : t0 + span * (static_cast<double>(i) / steps);
    const NavState start = delayed_;
    inputs_.history().AdvanceTo(t_i, config_.gravity, &delayed_);
    if (delayed_.t > start.t) {
      P_.Predict(start, delayed_, noise_, config_.gravity);
    }
  }
}

void EkfEstimator::Fuse(const PoseInput& pose) {
  ErrorCovariance::Vector15 dx = ErrorCovariance::Vector15::Zero();
  const double position_variance = config_.position_noise_std * config_.position_noise_std;
  P_.Fuse(ErrorCovariance::kPosition, pose.p_WB - delayed_.p_WB, position_variance, &dx);
  if (pose.has_attitude && config_.fuse_attitude) {
    // small-angle error in body axes: q_pose = q * exp(residual)
    const Eigen::Vector3d residual =
        QuaternionLog(delayed_.q_WB.conjugate() * pose.q_WB.normalized());
    const double attitude_variance = config_.attitude_noise_std * config_.attitude_noise_std;
    P_.Fuse(ErrorCovariance::kAttitude, residual, attitude_variance, &dx);
  }
  // inject the error estimate into the nominal state, then reset the error to zero
  const Eigen::Vector3d dtheta = dx.segment<3>(ErrorCovariance::kAttitude);
  delayed_.p_WB += dx.segment<3>(ErrorCovariance::kPosition);
  delayed_.v_WB += dx.segment<3>(ErrorCovariance::kVelocity);
  delayed_.q_WB = (delayed_.q_WB * QuaternionExp(dtheta)).normalized();
  delayed_.gyro_bias_B += dx.segment<3>(ErrorCovariance::kGyroBias);
  delayed_.accel_bias_B += dx.segment<3>(ErrorCovariance::kAccelBias);
  UpdateWorldAcceleration(config_.gravity, &delayed_);
  if (dtheta.squaredNorm() > kResetJacobianAngle * kResetJacobianAngle) {
    P_.ResetAttitude(dtheta);
  }
  if (!P_.Healthy() || !Finite(delayed_)) {
    Restart();
  }
}

void EkfEstimator::Repropagate() {
  output_ = delayed_;
  inputs_.history().PropagateToNewest(config_.gravity, &output_);
}

void EkfEstimator::PublishEstimate() { PublishOutput(output_, inputs_, initialised_, &estimate_); }

void EkfEstimator::PublishFilterState() {
  estimate_.accel_bias_B = delayed_.accel_bias_B;
  estimate_.gyro_bias_B = delayed_.gyro_bias_B;
  estimate_.covariance_diag = P_.diagonal();
}

StateEstimate EkfEstimator::DelayedEstimate() const {
  StateEstimate delayed;
  delayed.stamp = delayed_.t;
  delayed.p_WB = delayed_.p_WB;
  delayed.v_WB = delayed_.v_WB;
  delayed.q_WB = delayed_.q_WB;
  delayed.omega_B = delayed_.imu.omega_B - delayed_.gyro_bias_B;
  delayed.accel_bias_B = delayed_.accel_bias_B;
  delayed.gyro_bias_B = delayed_.gyro_bias_B;
  delayed.covariance_diag = P_.diagonal();
  delayed.valid = initialised_;
  return delayed;
}

}  // namespace deltabench::estimator
