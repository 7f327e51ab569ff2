#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "common/param_spec.h"

namespace deltabench::wind {

/// Unit conversions used by the MIL-spec formulas.
inline constexpr double kFoot = 0.3048;           ///< m per ft
inline constexpr double kKnot = 1852.0 / 3600.0;  ///< m/s per kt
/// Height of the MIL-F-8785C reference wind W20 (20 ft) [m].
inline constexpr double kHeight20ft = 20.0 * kFoot;
/// MIL-F-8785C log-law roughness lengths z0 [m]: 0.15 ft for the terminal flight phases
/// (category C), 2.0 ft for the other phases.
inline constexpr double kRoughnessTerminal = 0.15 * kFoot;
inline constexpr double kRoughnessOther = 2.0 * kFoot;

/// Vertical profile of the mean wind.
enum class ShearModel {
  kNone,   ///< same speed at every height
  kLog,    ///< MIL-F-8785C: u(h) = u_ref ln(h/z0) / ln(h_ref/z0), h clamped to >= 3 ft
  kPower,  ///< u(h) = u_ref (h/h_ref)^exponent (1/7 by default), h clamped to >= 0
};

/// Spectral model of the turbulence.
enum class TurbulenceModel { kNone, kDryden, kVonKarman };

/// Which specification states the scale lengths. The two describe the same spectra:
/// MIL-HDBK-1797 writes L_v and L_w half as long as MIL-F-8785C (L_u is the same).
enum class TurbulenceForm { kMilF8785c, kMilHdbk1797 };

/// Where the turbulence intensities and scale lengths come from.
enum class TurbulenceIntensity {
  kLight,     ///< low-altitude model, W20 = 15 kt
  kModerate,  ///< low-altitude model, W20 = 30 kt
  kSevere,    ///< low-altitude model, W20 = 45 kt
  kW20,       ///< low-altitude model, W20 = TurbulenceConfig::w20
  kMeanWind,  ///< low-altitude model, W20 = the mean wind's speed at 20 ft
  kDirect,    ///< TurbulenceConfig::sigma and ::length as given
};

/// The speed V_eff that converts the time step into the distance step of the frozen field.
enum class ConvectionSpeed {
  /// V_eff = max(U_mean(turbulence.height), v_min), independent of the vehicle: the field
  /// is frozen in the air mass and convected past fixed points by the mean wind, so every
  /// controller flown on the same seed meets the same wind at the same place and time
  /// (common random numbers). The default.
  kMean,
  /// V_eff = max(|v_vehicle - U_mean(h_vehicle)|, v_min): the process advances with the
  /// vehicle's air-relative path length, so its realisation in time depends on the
  /// trajectory (and hence on the controller).
  kVehicle,
};

/// Distribution of a random gust's amplitude (a signed magnitude along its direction).
enum class GustAmplitudeDistribution {
  kUniform,  ///< uniform in [amplitude_min, amplitude_max]
  kNormal,   ///< normal N(amplitude_mean, amplitude_std^2)
};

/// Distribution of a random gust's horizontal direction (azimuth).
enum class GustDirection {
  kUniform,     ///< azimuth uniform in [0, 360) deg
  kAroundMean,  ///< azimuth normal around the mean wind direction, std direction_spread_deg
};

/// Mean wind and its shear profile. Height is the world z coordinate (ground at z = 0).
struct MeanWindConfig {
  double speed{0.0};                     ///< m/s, mean wind speed at reference_height (>= 0)
  double reference_height{kHeight20ft};  ///< m; the default 20 ft makes `speed` the W20
  /// deg, the direction the wind blows TOWARD, as an angle in the world x-y plane measured
  /// counter-clockwise from +x_W (east) toward +y_W (north): 0 = blowing toward east (a
  /// west wind), 90 = toward north. The wind vector is speed * (cos, sin, 0). See
  /// DirectionFromMeteorological for the "from, clockwise from north" convention.
  double direction_deg{0.0};
  ShearModel shear{ShearModel::kNone};
  double roughness_length{kRoughnessTerminal};  ///< m, z0 of the log law (0 < z0 < 3 ft)
  double power_exponent{1.0 / 7.0};             ///< -, exponent of the power law
};

/// Continuous turbulence (frozen field convected by the mean wind, Taylor's hypothesis).
struct TurbulenceConfig {
  TurbulenceModel model{TurbulenceModel::kNone};
  TurbulenceForm form{TurbulenceForm::kMilF8785c};
  TurbulenceIntensity intensity{TurbulenceIntensity::kModerate};
  double w20{0.0};  ///< m/s, wind speed at 20 ft for intensity kW20
  /// m above ground where the low-altitude sigmas and scale lengths and the convection
  /// speed U_mean are evaluated (fixed, so that they do not depend on the trajectory). The
  /// low-altitude table clips it to [10 ft, 1000 ft].
  double height{2.0};
  Eigen::Vector3d sigma{1.0, 1.0, 1.0};     ///< m/s, (u, v, w) for intensity kDirect
  Eigen::Vector3d length{20.0, 20.0, 3.0};  ///< m, (L_u, L_v, L_w) in `form`'s convention, kDirect
  double v_min{0.5};                        ///< m/s, lower bound of V_eff (> 0)
  ConvectionSpeed v_eff{ConvectionSpeed::kMean};
  /// m of frozen field kept behind the newest generated sample: points further downstream
  /// of the newest sample than this see the oldest kept sample.
  double history{10.0};
};

/// A scheduled 1 - cosine gust, uniform in space, defined in time.
struct ScheduledGust {
  double start{0.0};                                   ///< s, onset time
  Eigen::Vector3d amplitude{Eigen::Vector3d::Zero()};  ///< m/s, world frame, plateau value
  double rise{1.0};                                    ///< s, 1 - cosine ramp up (0 = step)
  double hold{0.0};                                    ///< s, plateau
  double fall{1.0};                                    ///< s, 1 - cosine ramp down (0 = step)
};

/// Random 1 - cosine gusts arriving as a Poisson process; each gust's parameters are drawn
/// independently. Overlapping gusts add up.
struct RandomGustConfig {
  double rate{0.0};   ///< 1/s, mean arrival rate (0 = no random gusts)
  double begin{0.0};  ///< s, first time a gust may start
  double end{std::numeric_limits<double>::infinity()};  ///< s, no gust starts at or after it
  GustAmplitudeDistribution amplitude_distribution{GustAmplitudeDistribution::kUniform};
  double amplitude_min{0.0};   ///< m/s, uniform distribution
  double amplitude_max{2.0};   ///< m/s, uniform distribution
  double amplitude_mean{0.0};  ///< m/s, normal distribution
  double amplitude_std{1.0};   ///< m/s, normal distribution
  GustDirection direction{GustDirection::kUniform};
  double direction_spread_deg{30.0};  ///< deg, std of the azimuth for kAroundMean
  double elevation_min_deg{0.0};      ///< deg, elevation drawn uniform in [min, max]
  double elevation_max_deg{0.0};      ///< deg
  double rise_min{0.5};               ///< s, rise drawn uniform in [min, max]
  double rise_max{2.0};               ///< s
  double hold_min{0.0};               ///< s
  double hold_max{1.0};               ///< s
  double fall_min{0.5};               ///< s
  double fall_max{2.0};               ///< s
};

struct GustConfig {
  std::vector<ScheduledGust> scheduled;
  RandomGustConfig random;
};

/// The composition of the wind field: mean wind (+ shear) + turbulence + gusts.
struct WindConfig {
  MeanWindConfig mean;
  TurbulenceConfig turbulence;
  GustConfig gusts;
};

/// The wind's keys, each with its unit, range and help (common/param_spec.h): the mean wind
/// (wind.speed, ...), the turbulence level (wind.turbulence), the turbulence's other keys
/// (wind.turbulence_form, ...), the gusts (wind.gusts, wind.gust_rate, ...); and all of them
/// on a WindConfig. The turbulence model has no key here: it is derived (none, or a spectrum).
const params::SpecList<MeanWindConfig>& MeanWindSpecs();
const params::Spec<TurbulenceConfig>& TurbulenceIntensitySpec();
const params::SpecList<TurbulenceConfig>& TurbulenceSpecs();
const params::SpecList<GustConfig>& GustSpecs();
const params::SpecList<WindConfig>& WindSpecs();

/// Checks every field against its key (WindSpecs) and what no single key says (the log law's
/// reference height, ordered drawn ranges, the random gusts' window); throws
/// std::invalid_argument naming the keys, e.g. "key 'wind.v_min' value '0': expected a
/// number in [0.01, 50] [m/s] (out of range)".
void Validate(const WindConfig& config);

/// Name <-> enum helpers for configuration files. The Parse* functions throw
/// std::invalid_argument naming the accepted names, e.g. "unknown turbulence model 'x'
/// (expected none, dryden, von_karman)".
ShearModel ParseShearModel(std::string_view name);
TurbulenceModel ParseTurbulenceModel(std::string_view name);
TurbulenceForm ParseTurbulenceForm(std::string_view name);
TurbulenceIntensity ParseTurbulenceIntensity(std::string_view name);
ConvectionSpeed ParseConvectionSpeed(std::string_view name);
GustAmplitudeDistribution ParseGustAmplitudeDistribution(std::string_view name);
GustDirection ParseGustDirection(std::string_view name);

std::string ToString(ShearModel value);
std::string ToString(TurbulenceModel value);
std::string ToString(TurbulenceForm value);
std::string ToString(TurbulenceIntensity value);
std::string ToString(ConvectionSpeed value);
std::string ToString(GustAmplitudeDistribution value);
std::string ToString(GustDirection value);

/// Converts a meteorological wind direction (where the wind comes FROM, clockwise from
/// north, deg) into MeanWindConfig::direction_deg (toward, counter-clockwise from east).
double DirectionFromMeteorological(double from_deg_cw_from_north);

}  // namespace deltabench::wind
