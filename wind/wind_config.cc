#include "wind/wind_config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "common/enum_names.h"
#include "common/number_text.h"

namespace deltabench::wind {

namespace {

using params::SpecList;

constexpr EnumNames<ShearModel, 3> kShear{
    {{ShearModel::kNone, "none"}, {ShearModel::kLog, "log"}, {ShearModel::kPower, "power"}}};
constexpr EnumNames<TurbulenceModel, 3> kModel{{{TurbulenceModel::kNone, "none"},
                                                {TurbulenceModel::kDryden, "dryden"},
                                                {TurbulenceModel::kVonKarman, "von_karman"}}};
constexpr EnumNames<TurbulenceForm, 2> kForm{
    {{TurbulenceForm::kMilF8785c, "mil_f_8785c"}, {TurbulenceForm::kMilHdbk1797, "mil_hdbk_1797"}}};
constexpr EnumNames<TurbulenceIntensity, 6> kIntensity{{{TurbulenceIntensity::kLight, "light"},
                                                        {TurbulenceIntensity::kModerate, "moderate"},
                                                        {TurbulenceIntensity::kSevere, "severe"},
                                                        {TurbulenceIntensity::kW20, "w20"},
                                                        {TurbulenceIntensity::kMeanWind, "mean_wind"},
                                                        {TurbulenceIntensity::kDirect, "direct"}}};
constexpr EnumNames<ConvectionSpeed, 2> kConvection{
    {{ConvectionSpeed::kMean, "mean"}, {ConvectionSpeed::kVehicle, "vehicle"}}};
constexpr EnumNames<GustAmplitudeDistribution, 2> kAmplitude{
    {{GustAmplitudeDistribution::kUniform, "uniform"}, {GustAmplitudeDistribution::kNormal, "normal"}}};
constexpr EnumNames<GustDirection, 2> kDirection{
    {{GustDirection::kUniform, "uniform"}, {GustDirection::kAroundMean, "around_mean"}}};

template <typename C, typename E, std::size_t N, typename F>
params::Spec<C> EnumKey(std::string key, F field, const EnumNames<E, N>& names,
                        std::string help) {
  std::vector<std::pair<std::string, E>> choices;
  for (const auto& [value, text] : names) choices.emplace_back(text, value);
  return params::Choice<C, E>(std::move(key), field, std::move(choices), std::move(help));
}

// "start,ax,ay,az,rise,hold,fall; ..." -> scheduled gusts
params::Spec<GustConfig> ScheduledGustsSpec() {
  params::Spec<GustConfig> p;
  p.key = "wind.gusts";
  p.help = "scheduled 1-cosine gusts 'start,ax,ay,az,rise,hold,fall; ...' (s, m/s world, s)";
  p.expected = "gusts 'start,ax,ay,az,rise,hold,fall; ...' (7 numbers each, times >= 0)";
  p.offset = params::OffsetOf<GustConfig>(&GustConfig::scheduled);
  p.parse = [](GustConfig& c, const std::string& s) {
    std::vector<ScheduledGust> gusts;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = std::min(s.find(';', start), s.size());
      const std::string item = s.substr(start, end - start);
      start = end + 1;
      if (item.find_first_not_of(" \t") == std::string::npos) continue;
      const std::vector<std::string> f = params::SplitList(item);
      if (f.size() != 7) throw std::invalid_argument("need 7 numbers per gust");
      ScheduledGust g;
      g.start = ParseNumber(f[0]);
      g.amplitude = {ParseNumber(f[1]), ParseNumber(f[2]), ParseNumber(f[3])};
      g.rise = ParseNumber(f[4]);
      g.hold = ParseNumber(f[5]);
      g.fall = ParseNumber(f[6]);
      if (g.start < 0 || g.rise < 0 || g.hold < 0 || g.fall < 0) {
        throw std::invalid_argument("negative time");
      }
      gusts.push_back(g);
    }
    c.scheduled = gusts;
  };
  p.format = [](const GustConfig& c) {
    std::string out;
    for (const ScheduledGust& g : c.scheduled) {
      if (!out.empty()) out += "; ";
      out += FormatDouble(g.start) + "," + params::FormatVec3(g.amplitude) + "," +
             FormatDouble(g.rise) + "," + FormatDouble(g.hold) + "," + FormatDouble(g.fall);
    }
    return out;
  };
  return p;
}

SpecList<MeanWindConfig> BuildMeanWindSpecs() {
  using M = MeanWindConfig;
  static const params::NumberRow<M> wind[] = {
      {"wind.speed", &M::speed, {0.0, 100.0}, "m/s", "mean wind speed at wind.reference_height"},
      {"wind.reference_height", &M::reference_height, {0.1, 1000.0}, "m",
       "height of wind.speed (default 20 ft = 6.096 m: the W20)"},
      {"wind.direction", &M::direction_deg, {-360.0, 360.0}, "deg",
       "azimuth the wind blows toward, counter-clockwise from east (x)"},
  };
  static const params::NumberRow<M> shear[] = {
      {"wind.roughness", &M::roughness_length, {1e-4, 0.9}, "m",
       "log-law roughness z0 (0.0457 m = 0.15 ft, terminal phases)"},
      {"wind.power_exponent", &M::power_exponent, {0.01, 1.0}, "", "power-law exponent"},
  };
  SpecList<M> specs;
  params::AddNumbers(&specs, wind);
  specs.push_back(EnumKey<M>("wind.shear", &M::shear, kShear,
                             "wind shear with height: none, MIL-F-8785C log law, or power law"));
  params::AddNumbers(&specs, shear);
  return specs;
}

SpecList<TurbulenceConfig> BuildTurbulenceSpecs() {
  using T = TurbulenceConfig;
  static const params::NumberRow<T> level[] = {
      {"wind.turbulence_w20", &T::w20, {0.0, 100.0}, "m/s", "W20 for wind.turbulence = w20"},
      {"wind.turbulence_height", &T::height, {0.1, 304.8}, "m",
       "height the low-altitude intensities and scale lengths are evaluated at"},
  };
  SpecList<T> specs{EnumKey<T>("wind.turbulence_form", &T::form, kForm,
                               "specification the spectra and scale lengths follow")};
  params::AddNumbers(&specs, level);
  specs.push_back(params::Vector3<T>("wind.turbulence_sigma", &T::sigma, 0.0, 50.0, "m/s",
                                     "sigma_u,v,w for wind.turbulence = direct"));
  specs.push_back(params::Vector3<T>(
      "wind.turbulence_length", &T::length, 0.01, 1e4, "m",
      "L_u,v,w for wind.turbulence = direct (in wind.turbulence_form's convention)"));
  specs.push_back(params::Number<T>("wind.v_min", &T::v_min, 0.01, 50.0, "m/s",
                                    "lower bound of the convection speed"));
  specs.push_back(EnumKey<T>("wind.v_eff", &T::v_eff, kConvection,
                             "frozen field convected at the mean wind (same series for every "
                             "controller) or at the vehicle's air-relative speed"));
  specs.push_back(params::Number<T>("wind.history", &T::history, 0.1, 1e4, "m",
                                    "length of frozen field kept downstream of the vehicle"));
  return specs;
}

SpecList<GustConfig> BuildGustSpecs() {
  using R = RandomGustConfig;
  static const params::NumberRow<R> arrival[] = {
      {"wind.gust_rate", &R::rate, {0.0, 100.0}, "1/s",
       "mean arrival rate of random gusts (Poisson; 0: none)"},
      {"wind.gust_begin", &R::begin, {0.0, 1e6}, "s", "first time a random gust may start"},
  };
  static const params::NumberRow<R> amplitude[] = {
      {"wind.gust_amplitude_min", &R::amplitude_min, {0.0, 100.0}, "m/s",
       "uniform amplitude lower bound"},
      {"wind.gust_amplitude_max", &R::amplitude_max, {0.0, 100.0}, "m/s",
       "uniform amplitude upper bound"},
      {"wind.gust_amplitude_mean", &R::amplitude_mean, {-100.0, 100.0}, "m/s",
       "normal amplitude mean"},
      {"wind.gust_amplitude_std", &R::amplitude_std, {0.0, 100.0}, "m/s",
       "normal amplitude standard deviation"},
  };
  static const params::NumberRow<R> shape[] = {
      {"wind.gust_direction_spread", &R::direction_spread_deg, {0.0, 180.0}, "deg",
       "std of the azimuth for around_mean"},
      {"wind.gust_rise_min", &R::rise_min, {0.0, 100.0}, "s", "random gust rise time, lower bound"},
      {"wind.gust_rise_max", &R::rise_max, {0.0, 100.0}, "s", "random gust rise time, upper bound"},
      {"wind.gust_hold_max", &R::hold_max, {0.0, 100.0}, "s",
       "random gust plateau, upper bound (lower: 0)"},
      {"wind.gust_fall_min", &R::fall_min, {0.0, 100.0}, "s", "random gust fall time, lower bound"},
      {"wind.gust_fall_max", &R::fall_max, {0.0, 100.0}, "s", "random gust fall time, upper bound"},
  };
  SpecList<R> random;
  params::AddNumbers(&random, arrival);
  random.push_back(EnumKey<R>("wind.gust_amplitude", &R::amplitude_distribution, kAmplitude,
                              "distribution of random gust amplitudes"));
  params::AddNumbers(&random, amplitude);
  random.push_back(EnumKey<R>("wind.gust_direction", &R::direction, kDirection,
                              "azimuth of random gusts: uniform, or normal around the mean wind"));
  params::AddNumbers(&random, shape);
  SpecList<GustConfig> specs{ScheduledGustsSpec()};
  params::MountAll(&specs, random, &GustConfig::random);
  return specs;
}

SpecList<WindConfig> BuildWindSpecs() {
  SpecList<WindConfig> specs;
  params::MountAll(&specs, MeanWindSpecs(), &WindConfig::mean);
  specs.push_back(params::Mount<WindConfig>(TurbulenceIntensitySpec(), &WindConfig::turbulence));
  params::MountAll(&specs, TurbulenceSpecs(), &WindConfig::turbulence);
  params::MountAll(&specs, GustSpecs(), &WindConfig::gusts);
  return specs;
}

template <typename F>
std::string Key(const F& field) {
  return params::KeyOf(WindSpecs(), field);
}

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

// `lo` <= `hi`, two keys of a drawn range
template <typename F, typename G>
void RequireOrdered(double lo, double hi, const F& lo_field, const G& hi_field, const char* unit) {
  if (lo > hi) {
    Fail(Key(lo_field) + " = " + FormatDouble(lo) + " " + unit + " must be <= " + Key(hi_field) +
         " = " + FormatDouble(hi) + " " + unit);
  }
}

// what no single key says: the log law's reference height, the derived model, the random
// gusts' window, elevations and drawn ranges (hold_min and the elevations have no key)
void CheckAcrossKeys(const WindConfig& c) {
  if (c.mean.shear == ShearModel::kLog && !(c.mean.reference_height >= 3.0 * kFoot)) {
    Fail(Key([](auto& w) -> auto& { return w.mean.reference_height; }) + " = " +
         FormatDouble(c.mean.reference_height) + " m must be >= 0.9144 m (3 ft) with " +
         Key([](auto& w) -> auto& { return w.mean.shear; }) + " = log");
  }
  if (!Holds(kModel, c.turbulence.model)) {
    Fail("wind: invalid turbulence model " + NameOf(kModel, c.turbulence.model));
  }
  const RandomGustConfig& r = c.gusts.random;
  if (r.rate == 0.0) return;
  if (!(r.end > r.begin)) {
    Fail(Key([](auto& w) -> auto& { return w.gusts.random.begin; }) + " = " +
         FormatDouble(r.begin) + " s must be < the end of random gusts " + FormatDouble(r.end) +
         " s");
  }
  if (r.amplitude_distribution == GustAmplitudeDistribution::kUniform) {
    RequireOrdered(r.amplitude_min, r.amplitude_max,
                   [](auto& w) -> auto& { return w.gusts.random.amplitude_min; },
                   [](auto& w) -> auto& { return w.gusts.random.amplitude_max; }, "m/s");
  }
  if (!(r.elevation_min_deg >= -90.0 && r.elevation_max_deg <= 90.0 &&
        r.elevation_min_deg <= r.elevation_max_deg)) {
    Fail("wind.gusts.random.elevation_min_deg, elevation_max_deg: [" +
         FormatDouble(r.elevation_min_deg) + ", " + FormatDouble(r.elevation_max_deg) +
         "] deg must be an ordered range within [-90, 90]");
  }
  RequireOrdered(r.rise_min, r.rise_max, [](auto& w) -> auto& { return w.gusts.random.rise_min; },
                 [](auto& w) -> auto& { return w.gusts.random.rise_max; }, "s");
  if (!(r.hold_min >= 0.0 && r.hold_min <= r.hold_max)) {
    Fail("wind.gusts.random.hold_min = " + FormatDouble(r.hold_min) + " s must be in [0, " +
         Key([](auto& w) -> auto& { return w.gusts.random.hold_max; }) + "]");
  }
  RequireOrdered(r.fall_min, r.fall_max, [](auto& w) -> auto& { return w.gusts.random.fall_min; },
                 [](auto& w) -> auto& { return w.gusts.random.fall_max; }, "s");
}

}  // namespace

const params::SpecList<MeanWindConfig>& MeanWindSpecs() {
  static const auto specs = BuildMeanWindSpecs();
  return specs;
}

const params::Spec<TurbulenceConfig>& TurbulenceIntensitySpec() {
  static const params::Spec<TurbulenceConfig> spec = EnumKey<TurbulenceConfig>(
      "wind.turbulence", &TurbulenceConfig::intensity, kIntensity,
      "turbulence level: none, MIL-spec light/moderate/severe (W20 15/30/45 kt), w20 "
      "(wind.turbulence_w20), mean_wind (W20 from the mean wind) or direct (sigma, length)");
  return spec;
}

const params::SpecList<TurbulenceConfig>& TurbulenceSpecs() {
  static const auto specs = BuildTurbulenceSpecs();
  return specs;
}

const params::SpecList<GustConfig>& GustSpecs() {
  static const auto specs = BuildGustSpecs();
  return specs;
}

const params::SpecList<WindConfig>& WindSpecs() {
  static const auto specs = BuildWindSpecs();
  return specs;
}

void Validate(const WindConfig& config) {
  params::Check(config, WindSpecs());
  CheckAcrossKeys(config);
}

ShearModel ParseShearModel(std::string_view name) { return ParseName(kShear, name, "shear"); }
TurbulenceModel ParseTurbulenceModel(std::string_view name) {
  return ParseName(kModel, name, "turbulence model");
}
TurbulenceForm ParseTurbulenceForm(std::string_view name) {
  return ParseName(kForm, name, "turbulence form");
}
TurbulenceIntensity ParseTurbulenceIntensity(std::string_view name) {
  return ParseName(kIntensity, name, "turbulence intensity");
}
ConvectionSpeed ParseConvectionSpeed(std::string_view name) {
  return ParseName(kConvection, name, "convection speed");
}
GustAmplitudeDistribution ParseGustAmplitudeDistribution(std::string_view name) {
  return ParseName(kAmplitude, name, "gust amplitude distribution");
}
GustDirection ParseGustDirection(std::string_view name) {
  return ParseName(kDirection, name, "gust direction");
}

std::string ToString(ShearModel value) { return NameOf(kShear, value); }
std::string ToString(TurbulenceModel value) { return NameOf(kModel, value); }
std::string ToString(TurbulenceForm value) { return NameOf(kForm, value); }
std::string ToString(TurbulenceIntensity value) { return NameOf(kIntensity, value); }
std::string ToString(ConvectionSpeed value) { return NameOf(kConvection, value); }
std::string ToString(GustAmplitudeDistribution value) { return NameOf(kAmplitude, value); }
std::string ToString(GustDirection value) { return NameOf(kDirection, value); }

double DirectionFromMeteorological(double from_deg_cw_from_north) {
  // toward = from + 180 (clockwise from north); counter-clockwise from east = 90 - toward
  const double d = std::fmod(-90.0 - from_deg_cw_from_north, 360.0);
  return d < 0.0 ? d + 360.0 : d + 0.0;  // + 0.0 turns -0 into 0
}

}  // namespace deltabench::wind
