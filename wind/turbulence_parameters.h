#pragma once

#include <Eigen/Core>

#include "wind/wind_config.h"

namespace deltabench::wind {

/// MIL-F-8785C low-altitude turbulence (h < 1000 ft) at one height.
struct LowAltitudeTurbulence {
  Eigen::Vector3d sigma;   ///< m/s, (sigma_u, sigma_v, sigma_w)
  Eigen::Vector3d length;  ///< m, (L_u, L_v, L_w) in the MIL-F-8785C convention
};

/// The low-altitude model: with h in feet clipped to [10, 1000],
/// L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
/// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
/// `height` [m] above ground, `w20` [m/s] wind speed at 20 ft.
LowAltitudeTurbulence LowAltitudeMilF8785c(double height, double w20);

/// W20 [m/s] of the intensity presets: light 15 kt, moderate 30 kt, severe 45 kt.
double PresetW20(TurbulenceIntensity intensity);

/// The turbulence parameters a configuration resolves to.
struct TurbulenceParameters {
  double w20{0.0};                                  ///< m/s, the W20 used (0 for kDirect)
  double height{0.0};                               ///< m, TurbulenceConfig::height as given
  Eigen::Vector3d sigma{Eigen::Vector3d::Zero()};   ///< m/s, (u, v, w)
  Eigen::Vector3d length{Eigen::Vector3d::Zero()};  ///< m, (L_u, L_v, L_w) in config's form
  /// m, the scale lengths in the MIL-F-8785C convention, used by the filters (for
  /// MIL-HDBK-1797, L_v and L_w are doubled; the spectra are then identical).
  Eigen::Vector3d filter_length{Eigen::Vector3d::Zero()};
  /// m/s, U_mean(height) = speed of the mean wind at `height`.
  double mean_speed{0.0};
  /// m/s, max(mean_speed, v_min): the convection speed of mode ConvectionSpeed::kMean and
  /// the nominal speed that sets the grid step of the frozen field (grid step = it * dt).
  double convection_speed{0.0};
};

/// Resolves intensities, scale lengths and the convection speed. Does not validate: call
/// Validate(config) first.
TurbulenceParameters ResolveTurbulence(const WindConfig& config);

}  // namespace deltabench::wind
