#include "wind/mean_wind.h"

#include <algorithm>
#include <cmath>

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

Eigen::Vector3d MeanWind::VelocityAt(double /*t*/, const Eigen::Vector3d& p_W) {
  return profile_.VelocityAt(p_W.z());
}

}  // namespace deltabench::wind
