#include "control/hover_thrust_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include "common/number_text.h"

namespace deltabench::control {
namespace {

constexpr double kInitialMeasurementVariance = 5.0;  // (m/s^2)^2
constexpr double kMinMeasurementVariance = 1.0;      // (m/s^2)^2
constexpr double kMaxMeasurementVariance = 400.0;    // (m/s^2)^2
constexpr double kNoiseLearningTime = 2.0;           // s
constexpr double kResidualLowPassTime = 1.0;         // s
constexpr double kRecoveryRatio = 0.2;               // low-passed signed test ratio
constexpr double kRecoveryBump = 1000.0;             // x sigma_q^2 dt
constexpr double kValidVariance = 1e-3;              // normalised thrust^2
constexpr double kValidHoldTime = 2.0;               // s
constexpr double kMinVariance = 1e-10;
constexpr double kMaxVariance = 1.0;
constexpr double kAbsoluteMin = 0.1;  // normalised thrust
constexpr double kAbsoluteMax = 0.9;

}  // namespace

void ValidateHoverThrustEstimatorConfig(const HoverThrustEstimatorConfig& c) {
  params::Check(c, HoverThrustEstimatorSpecs());
}

HoverThrustEstimator::HoverThrustEstimator(const HoverThrustEstimatorConfig& config,
                                           double hover_thrust, double gravity)
    : config_(config), h0_(hover_thrust), g_(gravity) {
  ValidateHoverThrustEstimatorConfig(config);
  if (!(std::isfinite(hover_thrust) && hover_thrust > 0.0 && hover_thrust < 1.0)) {
    throw std::invalid_argument("HoverThrustEstimator: hover thrust " + FormatShort(hover_thrust) +
                                ", expected in (0, 1) (normalised)");
  }
  if (!(std::isfinite(gravity) && gravity > 0.0)) {
    throw std::invalid_argument("HoverThrustEstimator: gravity must be > 0 m/s^2");
  }
  h_min_ = std::max(h0_ - config.thrust_range, kAbsoluteMin);
  h_max_ = std::min(h0_ + config.thrust_range, kAbsoluteMax);
  Reset();
}

void HoverThrustEstimator::Reset() {
  h_ = std::clamp(h0_, h_min_, h_max_);
  p_ = std::max(config_.initial_error * config_.initial_error, kMinVariance);
  r_ = kInitialMeasurementVariance;
  residual_lpf_ = 0.0;
  ratio_lpf_ = 0.0;
  innovation_ = 0.0;
  valid_time_ = 0.0;
  valid_ = false;
}

void HoverThrustEstimator::ResetConverged(double hover_thrust, double dt) {
  Reset();
  h_ = std::clamp(hover_thrust, h_min_, h_max_);
  // steady state of the scalar Riccati recursion at hover (T_z = h):
  // H^2 P^2 + H^2 Q P - Q R = 0 with Q = (sigma_q dt)^2, H = -g / h
  const double q = std::pow(config_.process_noise * std::max(dt, 0.0), 2);
  const double h2 = std::pow(g_ / h_, 2);
  const double p = (-h2 * q + std::sqrt(h2 * h2 * q * q + 4.0 * h2 * q * r_)) / (2.0 * h2);
  p_ = std::clamp(p, kMinVariance, kMaxVariance);
  valid_time_ = kValidHoldTime;
  valid_ = p_ < kValidVariance;
}

void HoverThrustEstimator::SetEstimate(double hover_thrust) {
  if (std::isfinite(hover_thrust)) h_ = std::clamp(hover_thrust, h_min_, h_max_);
}

void HoverThrustEstimator::Update(double acc_z, double thrust_z, double speed_xy, double speed_z,
                                  double dt) {
  if (!(dt > 0.0) || !std::isfinite(acc_z) || !std::isfinite(thrust_z)) return;
  // predict: the hover thrust is a random walk
  p_ += std::pow(config_.process_noise * dt, 2);

  // fast horizontal or vertical flight biases the measurement: trust it less
  const double scale = std::max({std::abs(speed_xy) - config_.vxy_threshold + 1.0,
                                 std::abs(speed_z) - config_.vz_threshold + 1.0, 1.0});
  const double r_scaled = r_ * scale * scale;

  const double predicted = g_ * (thrust_z / h_ - 1.0);
  const double h_jac = -g_ * thrust_z / (h_ * h_);
  const double s = std::max(h_jac * h_jac * p_ + r_scaled, r_scaled);
  innovation_ = acc_z - predicted;
  const double ratio = innovation_ * innovation_ / (config_.acc_gate * config_.acc_gate * s);

  double residual = innovation_;
  if (ratio < 1.0) {
    const double k = p_ * h_jac / s;
    h_ = std::clamp(h_ + k * innovation_, h_min_, h_max_);
    p_ = std::clamp((1.0 - k * h_jac) * p_, kMinVariance, kMaxVariance);
    residual = acc_z - g_ * (thrust_z / h_ - 1.0);
  } else if (std::abs(ratio_lpf_) > kRecoveryRatio) {
    // samples keep failing the gate: the hover thrust changed, re-open the filter
    p_ = std::min(p_ + kRecoveryBump * config_.process_noise * config_.process_noise * dt,
                  kMaxVariance);
  }

  // residual bias and the signed test ratio, low-passed
  const double a_lpf = dt / (kResidualLowPassTime + dt);
  residual_lpf_ += a_lpf * (residual - residual_lpf_);
  const double signed_ratio = std::clamp(innovation_ >= 0.0 ? ratio : -ratio, -1.0, 1.0);
  ratio_lpf_ += a_lpf * (signed_ratio - ratio_lpf_);

  // measurement noise learned from the unbiased residual
  const double a_r = dt / (kNoiseLearningTime + dt);
  const double unbiased = residual - residual_lpf_;
  r_ = std::clamp((1.0 - a_r) * r_ + a_r * (unbiased * unbiased + h_jac * h_jac * p_),
                  kMinMeasurementVariance, kMaxMeasurementVariance);

  // valid once the variance has stayed small for a while (invalid at once otherwise)
  if (p_ < kValidVariance) {
    valid_time_ += dt;
  } else {
    valid_time_ = 0.0;
  }
  valid_ = p_ < kValidVariance && valid_time_ >= kValidHoldTime - 1e-9;
}

}  // namespace deltabench::control
