#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "physics/vehicle_config.h"

namespace deltabench::physics {

/// The four rotors of the X quadrotor: layout, motor lag and the thrust / yaw-moment map.
/// No Bullet here: the world applies the forces this model computes.
///
/// Motor lag is the exact discretisation of a first-order lag with time constant tau:
/// omega += (1 - exp(-dt / tau)) (omega_cmd - omega), then clamped to [omega_min,
/// omega_max].
class RotorModel {
 public:
  /// `config` must already be validated; `dt` [s] is the physics step.
  RotorModel(const QuadrotorConfig& config, double dt);

  /// Rotor i position [m] in B (from the base COM), i = 0..3.
  [[nodiscard]] const Eigen::Vector3d& Position(int i) const {
    return positions_[static_cast<std::size_t>(i)];
  }
  /// Yaw-moment sign s_i (+1, -1, +1, -1).
  [[nodiscard]] static double Sign(int i);

  /// Sets the commanded speeds [rad/s], clamped to [omega_min, omega_max].
  void SetCommand(const Eigen::Vector4d& omega_cmd);
  /// Sets actual and commanded speeds at once (clamped), no lag.
  void SetSpeeds(const Eigen::Vector4d& omega);
  /// Advances the motor lag by one step.
  void Advance();

  [[nodiscard]] const Eigen::Vector4d& omega() const { return omega_; }
  [[nodiscard]] const Eigen::Vector4d& command() const { return command_; }
  /// Thrust [N] of each rotor, k_f omega^2 along +z_B.
  [[nodiscard]] Eigen::Vector4d Thrust() const;
  /// Yaw moment [N m] of rotor i about +z_B: s_i k_m omega_i^2.
  [[nodiscard]] double YawMoment(int i) const;

 private:
  [[nodiscard]] Eigen::Vector4d Clamp(const Eigen::Vector4d& omega) const;

  QuadrotorConfig config_;
  double lag_factor_;
  Eigen::Vector4d omega_{Eigen::Vector4d::Zero()};
  Eigen::Vector4d command_{Eigen::Vector4d::Zero()};
  std::array<Eigen::Vector3d, 4> positions_;  // fixed in B, computed once
};

}  // namespace deltabench::physics
