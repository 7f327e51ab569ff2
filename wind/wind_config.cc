#include "wind/wind_config.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace deltabench::wind {

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

[[noreturn]] void Fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

void RequireFinite(const std::string& field, double v, const char* unit) {
  if (!std::isfinite(v)) Fail(field, Num(v) + " " + unit + " must be finite");
}

void RequireAtLeast(const std::string& field, double v, double lo, const char* unit) {
  RequireFinite(field, v, unit);
  if (!(v >= lo)) Fail(field, Num(v) + " " + unit + " must be >= " + Num(lo));
}

void RequireAbove(const std::string& field, double v, double lo, const char* unit) {
  RequireFinite(field, v, unit);
  if (!(v > lo)) Fail(field, Num(v) + " " + unit + " must be > " + Num(lo));
}

void RequireRange(const std::string& field, double lo, double hi, const char* unit) {
  RequireAtLeast(field + "_min", lo, 0.0, unit);
  RequireAtLeast(field + "_max", hi, 0.0, unit);
  if (lo > hi)
    Fail(field + "_min", Num(lo) + " " + unit + " must be <= " + field + "_max " + Num(hi));
}

// names of every enum, in enumerator order
template <typename E, size_t N>
struct Names {
  std::array<std::pair<E, const char*>, N> entries;
  const char* section;
  const char* what;

  [[nodiscard]] E Parse(std::string_view name) const {
    for (const auto& [value, text] : entries) {
      if (name == text) return value;
    }
    std::string expected;
    for (const auto& entry : entries) {
      if (!expected.empty()) expected += ", ";
      expected += entry.second;
    }
    throw std::invalid_argument(std::string(section) + ": unknown " + what + " '" +
                                std::string(name) + "' (expected " + expected + ")");
  }
  [[nodiscard]] bool Valid(E value) const {
    for (const auto& entry : entries) {
      if (entry.first == value) return true;
    }
    return false;
  }
  [[nodiscard]] std::string Print(E value) const {
    for (const auto& [v, text] : entries) {
      if (v == value) return text;
    }
    return "invalid(" + std::to_string(static_cast<int>(value)) + ")";
  }
};

constexpr Names<ShearModel, 3> kShear{
    {{{ShearModel::kNone, "none"}, {ShearModel::kLog, "log"}, {ShearModel::kPower, "power"}}},
    "wind.mean",
    "shear"};
constexpr Names<TurbulenceModel, 3> kModel{{{{TurbulenceModel::kNone, "none"},
                                             {TurbulenceModel::kDryden, "dryden"},
                                             {TurbulenceModel::kVonKarman, "von_karman"}}},
                                           "wind.turbulence",
                                           "model"};
constexpr Names<TurbulenceForm, 2> kForm{{{{TurbulenceForm::kMilF8785c, "mil_f_8785c"},
                                           {TurbulenceForm::kMilHdbk1797, "mil_hdbk_1797"}}},
                                         "wind.turbulence",
                                         "form"};
constexpr Names<TurbulenceIntensity, 6> kIntensity{{{{TurbulenceIntensity::kLight, "light"},
                                                     {TurbulenceIntensity::kModerate, "moderate"},
                                                     {TurbulenceIntensity::kSevere, "severe"},
                                                     {TurbulenceIntensity::kW20, "w20"},
                                                     {TurbulenceIntensity::kMeanWind, "mean_wind"},
                                                     {TurbulenceIntensity::kDirect, "direct"}}},
                                                   "wind.turbulence",
                                                   "intensity"};
constexpr Names<ConvectionSpeed, 2> kConvection{
    {{{ConvectionSpeed::kMean, "mean"}, {ConvectionSpeed::kVehicle, "vehicle"}}},
    "wind.turbulence",
    "v_eff"};
constexpr Names<GustAmplitudeDistribution, 2> kAmplitude{
    {{{GustAmplitudeDistribution::kUniform, "uniform"},
      {GustAmplitudeDistribution::kNormal, "normal"}}},
    "wind.gusts.random",
    "amplitude distribution"};
constexpr Names<GustDirection, 2> kDirection{
    {{{GustDirection::kUniform, "uniform"}, {GustDirection::kAroundMean, "around_mean"}}},
    "wind.gusts.random",
    "direction"};

template <typename E, size_t N>
void RequireEnum(const Names<E, N>& names, E value, const std::string& field) {
  if (!names.Valid(value))
    Fail(field, "invalid " + std::string(names.what) + " " + names.Print(value));
}

void ValidateMean(const MeanWindConfig& m) {
  RequireAtLeast("wind.speed", m.speed, 0.0, "m/s");
  RequireAbove("wind.reference_height", m.reference_height, 0.0, "m");
  RequireFinite("wind.direction", m.direction_deg, "deg");
  RequireEnum(kShear, m.shear, "wind.shear");
  if (m.shear == ShearModel::kLog) {
    RequireAbove("wind.roughness", m.roughness_length, 0.0, "m");
    if (!(m.roughness_length < 3.0 * kFoot)) {
      Fail("wind.roughness",
           Num(m.roughness_length) + " m must be < 0.9144 m (3 ft, the log law's lower clamp)");
    }
    if (!(m.reference_height >= 3.0 * kFoot)) {
      Fail("wind.reference_height",
           Num(m.reference_height) + " m must be >= 0.9144 m (3 ft) with the log shear");
    }
  }
  if (m.shear == ShearModel::kPower) {
    RequireAtLeast("wind.power_exponent", m.power_exponent, 0.0, "");
  }
}

void ValidateTurbulence(const TurbulenceConfig& t) {
  RequireEnum(kModel, t.model, "wind.turbulence_model");
  if (t.model == TurbulenceModel::kNone) return;
  RequireEnum(kForm, t.form, "wind.turbulence_form");
  RequireEnum(kIntensity, t.intensity, "wind.turbulence");
  RequireEnum(kConvection, t.v_eff, "wind.v_eff");
  RequireAbove("wind.v_min", t.v_min, 0.0, "m/s");
  RequireAbove("wind.history", t.history, 0.0, "m");
  RequireAbove("wind.turbulence_height", t.height, 0.0, "m");
  if (t.intensity == TurbulenceIntensity::kDirect) {
    const char* axes[3] = {"u", "v", "w"};
    for (int i = 0; i < 3; ++i) {
      RequireAtLeast(std::string("wind.turbulence_sigma.") + axes[i], t.sigma(i), 0.0, "m/s");
      RequireAbove(std::string("wind.turbulence_length.") + axes[i], t.length(i), 0.0, "m");
    }
  } else {
    if (t.height > 1000.0 * kFoot) {
      Fail("wind.turbulence_height",
           Num(t.height) +
               " m is above the low-altitude model's 304.8 m (1000 ft); give "
               "sigma and length directly (intensity direct)");
    }
    if (t.intensity == TurbulenceIntensity::kW20) {
      RequireAtLeast("wind.turbulence_w20", t.w20, 0.0, "m/s");
    }
  }
}

void ValidateGusts(const GustConfig& g) {
  for (size_t i = 0; i < g.scheduled.size(); ++i) {
    const ScheduledGust& s = g.scheduled[i];
    const std::string f = "wind.gusts (gust " + std::to_string(i + 1) + ") ";
    RequireFinite(f + "start", s.start, "s");
    for (int k = 0; k < 3; ++k) RequireFinite(f + "amplitude", s.amplitude(k), "m/s");
    RequireAtLeast(f + "rise", s.rise, 0.0, "s");
    RequireAtLeast(f + "hold", s.hold, 0.0, "s");
    RequireAtLeast(f + "fall", s.fall, 0.0, "s");
  }
  const RandomGustConfig& r = g.random;
  RequireAtLeast("wind.gust_rate", r.rate, 0.0, "1/s");
  if (r.rate == 0.0) return;
  RequireFinite("wind.gust_begin", r.begin, "s");
  if (!(r.end > r.begin)) {
    Fail("wind.gust_begin", Num(r.begin) + " s must be < the end of random gusts " + Num(r.end) + " s");
  }
  RequireEnum(kAmplitude, r.amplitude_distribution, "wind.gust_amplitude");
  if (r.amplitude_distribution == GustAmplitudeDistribution::kUniform) {
    RequireFinite("wind.gust_amplitude_min", r.amplitude_min, "m/s");
    RequireFinite("wind.gust_amplitude_max", r.amplitude_max, "m/s");
    if (r.amplitude_min > r.amplitude_max) {
      Fail("wind.gust_amplitude_min",
           Num(r.amplitude_min) + " m/s must be <= wind.gust_amplitude_max " + Num(r.amplitude_max) + " m/s");
    }
  } else {
    RequireFinite("wind.gust_amplitude_mean", r.amplitude_mean, "m/s");
    RequireAtLeast("wind.gust_amplitude_std", r.amplitude_std, 0.0, "m/s");
  }
  RequireEnum(kDirection, r.direction, "wind.gust_direction");
  RequireAtLeast("wind.gust_direction_spread", r.direction_spread_deg, 0.0, "deg");
  RequireFinite("wind.gusts.random.elevation_min_deg", r.elevation_min_deg, "deg");
  RequireFinite("wind.gusts.random.elevation_max_deg", r.elevation_max_deg, "deg");
  if (!(r.elevation_min_deg >= -90.0 && r.elevation_max_deg <= 90.0 &&
        r.elevation_min_deg <= r.elevation_max_deg)) {
    Fail("wind.gusts.random.elevation_min_deg",
         "[" + Num(r.elevation_min_deg) + ", " + Num(r.elevation_max_deg) +
             "] deg must be an ordered range within [-90, 90]");
  }
  RequireRange("wind.gust_rise", r.rise_min, r.rise_max, "s");
  RequireRange("wind.gust_hold", r.hold_min, r.hold_max, "s");
  RequireRange("wind.gust_fall", r.fall_min, r.fall_max, "s");
}

}  // namespace

void Validate(const WindConfig& config) {
  ValidateMean(config.mean);
  ValidateTurbulence(config.turbulence);
  ValidateGusts(config.gusts);
}

ShearModel ParseShearModel(std::string_view name) { return kShear.Parse(name); }
TurbulenceModel ParseTurbulenceModel(std::string_view name) { return kModel.Parse(name); }
TurbulenceForm ParseTurbulenceForm(std::string_view name) { return kForm.Parse(name); }
TurbulenceIntensity ParseTurbulenceIntensity(std::string_view name) {
  return kIntensity.Parse(name);
}
ConvectionSpeed ParseConvectionSpeed(std::string_view name) { return kConvection.Parse(name); }
GustAmplitudeDistribution ParseGustAmplitudeDistribution(std::string_view name) {
  return kAmplitude.Parse(name);
}
GustDirection ParseGustDirection(std::string_view name) { return kDirection.Parse(name); }

std::string ToString(ShearModel value) { return kShear.Print(value); }
std::string ToString(TurbulenceModel value) { return kModel.Print(value); }
std::string ToString(TurbulenceForm value) { return kForm.Print(value); }
std::string ToString(TurbulenceIntensity value) { return kIntensity.Print(value); }
std::string ToString(ConvectionSpeed value) { return kConvection.Print(value); }
std::string ToString(GustAmplitudeDistribution value) { return kAmplitude.Print(value); }
std::string ToString(GustDirection value) { return kDirection.Print(value); }

double DirectionFromMeteorological(double from_deg_cw_from_north) {
  // toward = from + 180 (clockwise from north); counter-clockwise from east = 90 - toward
  const double d = std::fmod(-90.0 - from_deg_cw_from_north, 360.0);
  return d < 0.0 ? d + 360.0 : d + 0.0;  // + 0.0 turns -0 into 0
}

}  // namespace deltabench::wind
