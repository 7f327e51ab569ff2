#include "wind/turbulence_parameters.h"

#include <algorithm>
#include <cmath>

#include "wind/mean_wind.h"

namespace deltabench::wind {

LowAltitudeTurbulence LowAltitudeMilF8785c(double height, double w20) {
  const double h = std::clamp(height / kFoot, 10.0, 1000.0);  // ft
  const double k = 0.177 + 0.000823 * h;
  const double l_uv = h / std::pow(k, 1.2) * kFoot;
  const double sigma_w = 0.1 * w20;
  const double sigma_uv = sigma_w / std::pow(k, 0.4);
  return LowAltitudeTurbulence{Eigen::Vector3d(sigma_uv, sigma_uv, sigma_w),
                               Eigen::Vector3d(l_uv, l_uv, h * kFoot)};
}

double PresetW20(TurbulenceIntensity intensity) {
  switch (intensity) {
    case TurbulenceIntensity::kLight:
      return 15.0 * kKnot;
    case TurbulenceIntensity::kModerate:
      return 30.0 * kKnot;
    case TurbulenceIntensity::kSevere:
      return 45.0 * kKnot;
    default:
      return 0.0;
  }
}

namespace {

// `length` [m] with its v and w scale lengths multiplied by `factor`. MIL-HDBK-1797 states
// L_v = L_u / 2 and L_w = h / 2, half the MIL-F-8785C lengths of the same spectra.
Eigen::Vector3d ScaleLateralAndVertical(Eigen::Vector3d length, double factor) {
  length(1) *= factor;
  length(2) *= factor;
  return length;
}

}  // namespace

TurbulenceParameters ResolveTurbulence(const WindConfig& config) {
  const TurbulenceConfig& tc = config.turbulence;
  const MeanWindProfile profile(config.mean);
  TurbulenceParameters p;
  p.height = tc.height;
  const bool hdbk = tc.form == TurbulenceForm::kMilHdbk1797;
  if (tc.intensity == TurbulenceIntensity::kDirect) {
    p.sigma = tc.sigma;
    p.length = tc.length;
    p.filter_length = hdbk ? ScaleLateralAndVertical(tc.length, 2.0) : tc.length;
  } else {
    switch (tc.intensity) {
      case TurbulenceIntensity::kW20:
        p.w20 = tc.w20;
        break;
      case TurbulenceIntensity::kMeanWind:
        p.w20 = profile.SpeedAt(kHeight20ft);
        break;
      default:
        p.w20 = PresetW20(tc.intensity);
        break;
    }
    const LowAltitudeTurbulence low = LowAltitudeMilF8785c(tc.height, p.w20);
    p.sigma = low.sigma;
    p.filter_length = low.length;
    p.length = hdbk ? ScaleLateralAndVertical(low.length, 0.5) : low.length;
  }
  p.mean_speed = profile.SpeedAt(tc.height);
  p.convection_speed = std::max(p.mean_speed, tc.v_min);
  return p;
}

}  // namespace deltabench::wind
