#include "wind/mean_wind.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace deltabench::wind {

MeanWindProfile::MeanWindProfile(const MeanWindConfig& config) : config_(config) {
  const double a = config.direction_deg * M_PI / 180.0;
  along_W_ = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  across_W_ = Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0);
}

double MeanWindProfile::SpeedAt(double height) const {
  switch (config_.shear) {
    case ShearModel::kNone:
      return config_.speed;
    case ShearModel::kLog: {
      // MIL-F-8785C; below 3 ft the law would turn negative
      const double h = std::max(height, 3.0 * kFoot);
      const double z0 = config_.roughness_length;
      return config_.speed * std::log(h / z0) / std::log(config_.reference_height / z0);
    }
    case ShearModel::kPower: {
      const double h = std::max(height, 0.0);
      return config_.speed * std::pow(h / config_.reference_height, config_.power_exponent);
    }
  }
  return config_.speed;
}

void MeanWind::set_speed(double speed) {
  if (!(speed >= 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument("wind.speed must be finite and >= 0 m/s");
  }
  MeanWindConfig c = profile_.config();
  c.speed = speed;
  profile_ = MeanWindProfile(c);
}

void MeanWind::set_direction_deg(double direction_deg) {
  if (!std::isfinite(direction_deg)) throw std::invalid_argument("wind.direction must be finite");
  MeanWindConfig c = profile_.config();
  c.direction_deg = direction_deg;
  profile_ = MeanWindProfile(c);
}

Eigen::Vector3d MeanWind::VelocityAt(double /*t*/, const Eigen::Vector3d& p_W) {
  return profile_.VelocityAt(p_W.z());
}

}  // namespace deltabench::wind
