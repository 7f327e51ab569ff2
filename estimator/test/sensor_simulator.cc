#include "estimator/test/sensor_simulator.h"

#include <cmath>

namespace deltabench::estimator::test {

SensorSimulator::SensorSimulator(const TruthTrajectory& truth, const SensorSimConfig& config,
                                 std::uint64_t seed)
    : trajectory_(truth),
      config_(config),
      imu_stream_(seed, streams::kImu),
      mocap_stream_(seed, streams::kMocap) {
  const double period = 1.0 / config.imu_rate_hz;
  accel_white_std_ = config.accel_noise_density / std::sqrt(period);
  gyro_white_std_ = config.gyro_noise_density / std::sqrt(period);
  accel_walk_std_ = config.accel_bias_random_walk * std::sqrt(period);
  gyro_walk_std_ = config.gyro_bias_random_walk * std::sqrt(period);
  accel_bias_ = Draw3(&imu_stream_, config.accel_bias_initial_std);
  gyro_bias_ = Draw3(&imu_stream_, config.gyro_bias_initial_std);
}

Eigen::Vector3d SensorSimulator::Draw3(RandomStream* stream, double sigma) {
  const double x = stream->Normal();
  const double y = stream->Normal();
  const double z = stream->Normal();
  return sigma * Eigen::Vector3d(x, y, z);
}

bool SensorSimulator::ImuDue(std::int64_t tick) const {
  // sample n on the first tick at or after n / rate (physics/sensors.h's schedule)
  const double per_tick = config_.imu_rate_hz * config_.physics_dt;
  auto count = [per_tick](std::int64_t k) {
    return static_cast<std::int64_t>(std::floor(static_cast<double>(k) * per_tick + 1e-9));
  };
  return tick == 0 || count(tick) != count(tick - 1);
}

const SensorTick& SensorSimulator::Step() {
  const std::int64_t tick = next_tick_++;
  const double t = static_cast<double>(tick) * config_.physics_dt;
  truth_ = trajectory_.At(t);
  out_ = SensorTick();
  out_.tick = tick;
  out_.t = t;

  if (ImuDue(tick)) {
    const Eigen::Matrix3d R_WB = truth_.q_WB.toRotationMatrix();
    const Eigen::Vector3d f_B =
        R_WB.transpose() * (truth_.a_WB + Eigen::Vector3d(0.0, 0.0, config_.gravity));
    const Eigen::Vector3d accel_noise = Draw3(&imu_stream_, accel_white_std_);
    const Eigen::Vector3d gyro_noise = Draw3(&imu_stream_, gyro_white_std_);
    out_.has_imu = true;
    out_.imu.stamp = t;
    out_.imu.specific_force_B = f_B + accel_bias_ + accel_noise;
    out_.imu.omega_B = truth_.omega_B + gyro_bias_ + gyro_noise;
    sample_accel_bias_ = accel_bias_;
    sample_gyro_bias_ = gyro_bias_;
    accel_bias_ += Draw3(&imu_stream_, accel_walk_std_);
    gyro_bias_ += Draw3(&imu_stream_, gyro_walk_std_);
  }

  if (tick % config_.mocap_period_ticks == 0) {
    const Eigen::Vector3d dp = Draw3(&mocap_stream_, config_.position_noise_std);
    const Eigen::Vector3d dtheta = Draw3(&mocap_stream_, config_.attitude_noise_std);
    PoseInput pose;
    pose.stamp = t;
    pose.p_WB = truth_.p_WB + dp;
    const double angle = dtheta.norm();
    const Eigen::Quaterniond noise =
        angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, dtheta / angle))
                    : Eigen::Quaterniond::Identity();
    pose.q_WB = (truth_.q_WB * noise).normalized();
    pose.has_attitude = true;
    const double period = config_.mocap_period_ticks * config_.physics_dt;
    pose.v_WB = have_previous_pose_ ? Eigen::Vector3d((pose.p_WB - previous_p_WB_) / period)
                                    : Eigen::Vector3d::Zero();
    pose.has_velocity = true;
    previous_p_WB_ = pose.p_WB;
    have_previous_pose_ = true;
    const bool dropped = t >= config_.dropout_begin && t < config_.dropout_end;
    if (!dropped) {
      in_flight_.emplace_back(tick + config_.mocap_latency_ticks, pose);
    }
  }
  if (!in_flight_.empty() && in_flight_.front().first <= tick) {
    out_.has_pose = true;
    out_.pose = in_flight_.front().second;
    in_flight_.pop_front();
  }
  return out_;
}

}  // namespace deltabench::estimator::test
