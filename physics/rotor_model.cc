#include "physics/rotor_model.h"

#include <cmath>

namespace deltabench::physics {

RotorModel::RotorModel(const QuadrotorConfig& config, double dt)
    : config_(config), lag_factor_(1.0 - std::exp(-dt / config.motor_time_constant)) {
  omega_ = Clamp(omega_);
  command_ = omega_;
  for (int i = 0; i < 4; ++i) {
    const double azimuth = M_PI / 4.0 + i * M_PI / 2.0;
    positions_[static_cast<std::size_t>(i)] =
        Eigen::Vector3d(config_.arm_length * std::cos(azimuth),
                        config_.arm_length * std::sin(azimuth), config_.rotor_height);
  }
}

double RotorModel::Sign(int i) { return (i % 2 == 0) ? 1.0 : -1.0; }

void RotorModel::SetCommand(const Eigen::Vector4d& omega_cmd) { command_ = Clamp(omega_cmd); }

void RotorModel::SetSpeeds(const Eigen::Vector4d& omega) {
  omega_ = Clamp(omega);
  command_ = omega_;
}

void RotorModel::Advance() { omega_ = Clamp(omega_ + lag_factor_ * (command_ - omega_)); }

Eigen::Vector4d RotorModel::Thrust() const { return config_.k_f * omega_.cwiseProduct(omega_); }

double RotorModel::YawMoment(int i) const {
  return Sign(i) * config_.km_over_kf * config_.k_f * omega_[i] * omega_[i];
}

Eigen::Vector4d RotorModel::Clamp(const Eigen::Vector4d& omega) const {
  return omega.cwiseMax(config_.omega_min).cwiseMin(config_.omega_max);
}

}  // namespace deltabench::physics
