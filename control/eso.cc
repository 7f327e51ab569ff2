#include "control/eso.h"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include "common/constants.h"
#include "common/number_text.h"

namespace deltabench::control {
namespace {

const EsoConfig& Validated(const EsoConfig& config) {
  ValidateEsoConfig(config);
  return config;
}

// (trace, sum of principal 2x2 minors, determinant): p(z) = z^3 - c0 z^2 + c1 z - c2
Eigen::Vector3d CharacteristicCoefficients(const Eigen::Matrix3d& m) {
  const double minors = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) + m(0, 0) * m(2, 2) -
                        m(0, 2) * m(2, 0) + m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
  return {m.trace(), minors, m.determinant()};
}

Eigen::Matrix3d CurrentErrorDynamics(const Eigen::Matrix3d& phi, const Eigen::Vector3d& gains) {
  // (I - L C) Phi with C = [1 0 0]
  return phi - gains * phi.row(0);
}

}  // namespace

void ValidateEsoConfig(const EsoConfig& config, const std::string& key) {
  if (!(std::isfinite(config.bandwidth) && config.bandwidth > 0.0)) {
    throw std::invalid_argument(key + ".bandwidth must be > 0 rad/s (got " +
                                FormatShort(config.bandwidth) + ")");
  }
  if (!(std::isfinite(config.rate_hz) && config.rate_hz > 0.0)) {
    throw std::invalid_argument(key + ".rate_hz must be > 0 Hz (got " +
                                FormatShort(config.rate_hz) + ")");
  }
  if (!(std::isfinite(config.b0) && config.b0 != 0.0)) {
    throw std::invalid_argument(key + ".b0 must be finite and non-zero (got " +
                                FormatShort(config.b0) + ")");
  }
  if (!(config.bandwidth < kPi * config.rate_hz)) {
    throw std::invalid_argument(key + ".bandwidth = " + FormatShort(config.bandwidth) +
                                " rad/s must be below pi * rate_hz = " +
                                FormatShort(kPi * config.rate_hz) + " rad/s (the Nyquist rate)");
  }
}

Eso::Eso(const EsoConfig& config) : config_(Validated(config)), dt_(1.0 / config.rate_hz) {
  const double t = dt_;
  phi_ << 1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0;
  gamma_ = Eigen::Vector3d(0.5 * t * t, t, 0.0) * config_.b0;
  // the characteristic polynomial of (I - L C) Phi is affine in L (rank-one update):
  // solve for the coefficients of (z - p)^3, p = e^{-w0 T}
  const double p = std::exp(-config_.bandwidth * t);
  const Eigen::Vector3d target(3.0 * p, 3.0 * p * p, p * p * p);
  const Eigen::Vector3d c0 = CharacteristicCoefficients(phi_);
  Eigen::Matrix3d jacobian;
  for (int i = 0; i < 3; ++i) {
    jacobian.col(i) =
        CharacteristicCoefficients(CurrentErrorDynamics(phi_, Eigen::Vector3d::Unit(i))) - c0;
  }
  gains_ = jacobian.partialPivLu().solve(target - c0);
  Reset();
}

void Eso::Reset(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& d) {
  p_ = p;
  v_ = v;
  d_ = d;
}

Eigen::Matrix3d Eso::ErrorDynamics() const { return CurrentErrorDynamics(phi_, gains_); }

void Eso::Update(const Eigen::Vector3d& p_measured, const Eigen::Vector3d& u_applied) {
  // predict every axis over the last interval with the held input
  const Eigen::Vector3d p_pred = p_ + dt_ * v_ + 0.5 * dt_ * dt_ * d_ + gamma_(0) * u_applied;
  const Eigen::Vector3d v_pred = v_ + dt_ * d_ + gamma_(1) * u_applied;
  const Eigen::Vector3d d_pred = d_;
  // correct with the new sample
  const Eigen::Vector3d innovation = p_measured - p_pred;
  p_ = p_pred + gains_(0) * innovation;
  v_ = v_pred + gains_(1) * innovation;
  d_ = d_pred + gains_(2) * innovation;
}

}  // namespace deltabench::control
