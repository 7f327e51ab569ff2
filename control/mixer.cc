#include "control/mixer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace deltabench::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The largest k in [0, 1] such that some collective shift c in (-inf, c_max] puts every
// b_i + c + k d_i into [t_min, t_max], and the shift closest to zero for that k. Every
// constraint is linear in k, so k follows in closed form; b must fit at k = 0.
struct Fit {
  double k{1.0};
  double shift{0.0};
};

Fit FitDelta(const Eigen::Vector4d& b, const Eigen::Vector4d& d, double t_min, double t_max,
             double c_max) {
  double k = 1.0;
  // a * k <= r, feasible at k = 0 (r >= 0 up to rounding)
  auto limit = [&k](double a, double r) {
    if (a > 0.0) k = std::min(k, std::max(0.0, r) / a);
  };
  const double span = t_max - t_min;
  for (int i = 0; i < 4; ++i) {
    // lower bound of rotor i below upper bound of rotor j
    for (int j = 0; j < 4; ++j) {
      if (i != j) limit(d(j) - d(i), span - b(j) + b(i));
    }
    // the shift rotor i needs to stay above t_min must be allowed
    if (c_max < kInf) limit(-d(i), c_max - t_min + b(i));
  }
  Fit fit;
  fit.k = k;
  const Eigen::Vector4d x = b + k * d;
  const double lo = t_min - x.minCoeff();
  const double hi = std::min(t_max - x.maxCoeff(), c_max);
  // the shift closest to zero inside [lo, hi] (lo wins on rounding)
  fit.shift = std::max(lo, std::min(0.0, hi));
  return fit;
}

}  // namespace

Mixer::Mixer(const VehicleModel& vehicle, const MixerConfig& config)
    : vehicle_(vehicle), config_(config) {
  if (!(vehicle.k_f > 0.0) || !(vehicle.arm_length > 0.0) || !(vehicle.km_over_kf > 0.0)) {
    throw std::invalid_argument("Mixer: k_f, arm_length and km_over_kf must be positive");
  }
  if (!(vehicle.omega_min >= 0.0) || !(vehicle.omega_max > vehicle.omega_min)) {
    throw std::invalid_argument("Mixer: need 0 <= omega_min < omega_max");
  }
  const double d = vehicle.arm_length * std::sqrt(0.5);
  const double kappa = vehicle.km_over_kf;
  // rotor i at azimuth 45° + i·90°: x_i = ±d, y_i = ±d; τ = r × (0, 0, T)
  allocation_ << 1.0, 1.0, 1.0, 1.0,  // collective
      d, d, -d, -d,                   // τ_x = Σ y_i T_i
      -d, d, d, -d,                   // τ_y = -Σ x_i T_i
      kappa, -kappa, kappa, -kappa;   // τ_z = Σ s_i κ T_i
  // rows are orthogonal: A^-1 = A^T diag(1 / |row|^2)
  const Eigen::Vector4d row_norm2(4.0, 4.0 * d * d, 4.0 * d * d, 4.0 * kappa * kappa);
  inverse_ = allocation_.transpose() * row_norm2.cwiseInverse().asDiagonal();
  rotor_thrust_min_ = vehicle.k_f * vehicle.omega_min * vehicle.omega_min;
  rotor_thrust_max_ = vehicle.k_f * vehicle.omega_max * vehicle.omega_max;
}

MixerResult Mixer::Mix(double thrust, const Eigen::Vector3d& torque) const {
  const double t_min = rotor_thrust_min_;
  const double t_max = rotor_thrust_max_;

  // collective alone, clamped to what four rotors can do
  const double demanded_per_rotor = std::clamp(thrust / 4.0, t_min, t_max);
  Eigen::Vector4d rotor = Eigen::Vector4d::Constant(demanded_per_rotor);

  // roll and pitch first: shift the collective (down; up only in airmode) to fit them
  const Eigen::Vector4d d_rp = inverse_.col(1) * torque.x() + inverse_.col(2) * torque.y();
  const Fit fit_rp = FitDelta(rotor, d_rp, t_min, t_max, config_.airmode ? kInf : 0.0);
  rotor += Eigen::Vector4d::Constant(fit_rp.shift) + fit_rp.k * d_rp;

  // then yaw, beside roll/pitch; without airmode the collective may come back up to the
  // demand but not above it
  const Eigen::Vector4d d_yaw = inverse_.col(3) * torque.z();
  const Fit fit_yaw = FitDelta(rotor, d_yaw, t_min, t_max, config_.airmode ? kInf : -fit_rp.shift);
  rotor += Eigen::Vector4d::Constant(fit_yaw.shift) + fit_yaw.k * d_yaw;

  MixerResult result;
  for (int i = 0; i < 4; ++i) {
    const double w = std::sqrt(std::max(rotor(i), 0.0) / vehicle_.k_f);
    result.omega(i) = std::clamp(w, vehicle_.omega_min, vehicle_.omega_max);
  }
  const Eigen::Vector4d wrench = Wrench(result.omega);
  result.thrust = wrench(0);
  result.torque = wrench.tail<3>();
  result.roll_pitch_scale = fit_rp.k;
  result.yaw_scale = fit_yaw.k;

  // per-axis report: the achieved value against the demand
  const double tol_force = 1e-9 * (1.0 + std::abs(thrust));
  if (result.thrust < thrust - tol_force) result.saturation.thrust_upper = true;
  if (result.thrust > thrust + tol_force) result.saturation.thrust_lower = true;
  for (int a = 0; a < 3; ++a) {
    const double tol = 1e-9 * (1.0 + std::abs(torque(a)));
    if (result.torque(a) < torque(a) - tol) result.saturation.upper[a] = true;
    if (result.torque(a) > torque(a) + tol) result.saturation.lower[a] = true;
  }
  result.saturated = result.saturation.Any();
  return result;
}

Eigen::Vector4d Mixer::Wrench(const Eigen::Vector4d& omega) const {
  return allocation_ * (vehicle_.k_f * omega.cwiseAbs2());
}

}  // namespace deltabench::control
