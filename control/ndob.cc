#include "control/ndob.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include "common/number_text.h"

namespace deltabench::control {
namespace {

void RequirePositive(double value, const std::string& key, const char* field, const char* unit) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(key + "." + field + " must be > 0 " + unit + " (got " +
                                FormatShort(value) + ")");
  }
}

const NdobConfig& Validated(const NdobConfig& config) {
  ValidateNdobConfig(config);
  return config;
}

}  // namespace

void ValidateNdobConfig(const NdobConfig& config, const std::string& key) {
  RequirePositive(config.gain, key, "gain", "kg/s");
  RequirePositive(config.mass, key, "mass", "kg");
  RequirePositive(config.rate_hz, key, "rate_hz", "Hz");
  if (!(std::isfinite(config.gravity) && config.gravity >= 0.0)) {
    throw std::invalid_argument(key + ".gravity must be >= 0 m/s^2 (got " +
                                FormatShort(config.gravity) + ")");
  }
  if (!(std::isfinite(config.cutoff_hz) && config.cutoff_hz > 0.0 &&
        config.cutoff_hz < 0.5 * config.rate_hz)) {
    throw std::invalid_argument(
        key + ".cutoff_hz must be in (0, " + FormatShort(0.5 * config.rate_hz) +
        ") Hz, below the Nyquist rate of rate_hz = " + FormatShort(config.rate_hz) + " Hz (got " +
        FormatShort(config.cutoff_hz) + ")");
  }
  const double lambda = config.gain / config.mass / config.rate_hz;
  if (!(lambda < 2.0)) {
    throw std::invalid_argument(key + ".gain: (gain / mass) / rate_hz = " + FormatShort(lambda) +
                                " must be < 2 for a stable discrete update (gain < " +
                                FormatShort(2.0 * config.mass * config.rate_hz) + " kg/s)");
  }
}

Ndob::Ndob(const NdobConfig& config)
    : config_(Validated(config)),
      lambda_(config.gain / config.mass / config.rate_hz),
      filter_(FilterKind::kLowPass, config.cutoff_hz, config.rate_hz) {
  Reset();
}

void Ndob::Reset(const Eigen::Vector3d& f0) {
  raw_ = f0;
  residual_ = f0;
  filter_.Reset(f0);
}

Eigen::Vector3d Ndob::WorldAcceleration(const Eigen::Vector3d& specific_force_B,
                                        const Eigen::Matrix3d& R_WB, double gravity) {
  return R_WB * specific_force_B - gravity * Eigen::Vector3d::UnitZ();
}

const Eigen::Vector3d& Ndob::Update(const Eigen::Vector3d& specific_force_B,
                                    const Eigen::Quaterniond& q_WB, double thrust) {
  const Eigen::Matrix3d R_WB = q_WB.normalized().toRotationMatrix();
  const Eigen::Vector3d a_W = WorldAcceleration(specific_force_B, R_WB, config_.gravity);
  const Eigen::Vector3d g_W = config_.gravity * Eigen::Vector3d::UnitZ();
  // the force the sample explains beyond thrust and weight
  residual_ = config_.mass * (a_W + g_W) - thrust * R_WB.col(2);
  raw_ += lambda_ * (residual_ - raw_);
  return filter_.Update(raw_);
}

}  // namespace deltabench::control
