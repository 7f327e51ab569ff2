#include "control/effector_estimator.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include "common/constants.h"
#include "common/number_text.h"

namespace deltabench::control {
namespace {

void RequireMass(double value, const std::string& key, const char* field) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    throw std::invalid_argument(key + "." + field + " must be >= 0 kg (got " + FormatShort(value) +
                                ")");
  }
}

void RequireCutoff(double value, double rate_hz, const std::string& key, const char* field) {
  if (!(std::isfinite(value) && value > 0.0 && value < 0.5 * rate_hz)) {
    throw std::invalid_argument(
        key + "." + field + " must be in (0, " + FormatShort(0.5 * rate_hz) +
        ") Hz, below the Nyquist rate of rate_hz = " + FormatShort(rate_hz) + " Hz (got " +
        FormatShort(value) + ")");
  }
}

const EffectorEstimatorConfig& Validated(const EffectorEstimatorConfig& config) {
  ValidateEffectorEstimatorConfig(config);
  return config;
}

}  // namespace

void ValidateEffectorEstimatorConfig(const EffectorEstimatorConfig& config,
                                     const std::string& key) {
  RequireMass(config.payload_mass, key, "payload_mass");
  RequireMass(config.moving_mass, key, "moving_mass");
  if (!(std::isfinite(config.rate_hz) && config.rate_hz > 0.0)) {
    throw std::invalid_argument(key + ".rate_hz must be > 0 Hz (got " +
                                FormatShort(config.rate_hz) + ")");
  }
  RequireCutoff(config.acceleration_cutoff_hz, config.rate_hz, key, "acceleration_cutoff_hz");
  RequireCutoff(config.high_pass_cutoff_hz, config.rate_hz, key, "high_pass_cutoff_hz");
}

EffectorEstimator::EffectorEstimator(const EffectorEstimatorConfig& config,
                                     const DeltaGeometry& geometry)
    : config_(Validated(config)),
      kinematics_(geometry),
      a_filter_(FilterKind::kLowPass, config.acceleration_cutoff_hz, config.rate_hz),
      split_(config.high_pass_cutoff_hz, config.rate_hz),
      high_pass_(FilterKind::kHighPass, config.high_pass_cutoff_hz, config.rate_hz) {
  Reset();
}

void EffectorEstimator::Reset() {
  started_ = false;
  valid_ = false;
  p_AE_.setZero();
  v_AE_.setZero();
  f_end_.setZero();
  f_high_.setZero();
  tau_high_.setZero();
  a_filter_.Reset(Eigen::Vector3d::Zero());
  split_.Reset(Eigen::Vector3d::Zero());
  high_pass_.Reset(Eigen::Vector3d::Zero());
}

void EffectorEstimator::Update(const Eigen::Vector3d& q, const Eigen::Vector3d& q_dot,
                               const Eigen::Matrix3d& R_WA) {
  // closed-form velocity and position; hold the last ones where the kinematics fail
  const std::optional<Eigen::Matrix3d> jacobian = kinematics_.TryJacobian(q);
  const std::optional<Eigen::Vector3d> position = kinematics_.TryForward(q);
  valid_ = jacobian.has_value() && position.has_value() && q_dot.allFinite();
  const Eigen::Vector3d v_prev = v_AE_;
  if (valid_) {
    v_AE_ = *jacobian * q_dot;
    p_AE_ = *position;
  }
  // the first sample only sets the reference of the backward difference
  const Eigen::Vector3d a_raw =
      started_ ? Eigen::Vector3d((v_AE_ - v_prev) * config_.rate_hz) : Eigen::Vector3d::Zero();
  started_ = started_ || valid_;
  a_filter_.Update(a_raw);
  // reaction on the base, fast part only
  f_end_ = (config_.payload_mass + config_.moving_mass) * (R_WA * a_filter_.output());
  if (config_.high_pass == EffectorHighPass::kComplementary) {
    split_.Update(f_end_);
    f_high_ = -split_.high();
  } else {
    f_high_ = -high_pass_.Update(f_end_);
  }
  tau_high_ = (R_WA * p_AE_).cross(f_high_);
}

std::complex<double> EffectorEstimator::AccelerationResponse(double frequency_hz) const {
  const double wt = 2.0 * kPi * frequency_hz / config_.rate_hz;
  const std::complex<double> difference =
      (1.0 - std::polar(1.0, -wt)) / std::complex<double>(0.0, wt);
  return difference * a_filter_.coefficients().Response(frequency_hz, config_.rate_hz);
}

}  // namespace deltabench::control
