// Keys of the [wind] section: mean wind and shear, turbulence, gusts.

#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario_params.h"

namespace deltabench::bench {
namespace {

using namespace wind;

// the wind module's name of an enum value (the names are written there, once)
template <typename E>
std::string Name(E value) {
  return ToString(value);
}  // NOLINT: enum names read better unqualified here

// "start,ax,ay,az,rise,hold,fall; ..." -> scheduled gusts
Param ScheduledGustsParam() {
  Param p;
  p.key = "wind.gusts";
  p.help = "scheduled 1-cosine gusts 'start,ax,ay,az,rise,hold,fall; ...' (s, m/s world, s)";
  p.expected = "gusts 'start,ax,ay,az,rise,hold,fall; ...' (7 numbers each, times >= 0)";
  p.parse = [](ScenarioConfig& c, const std::string& s) {
    std::vector<ScheduledGust> gusts;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = std::min(s.find(';', start), s.size());
      const std::string item = s.substr(start, end - start);
      start = end + 1;
      if (item.find_first_not_of(" \t") == std::string::npos) continue;
      const std::vector<std::string> f = SplitList(item);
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
    c.wind.gusts.scheduled = gusts;
  };
  p.format = [](const ScenarioConfig& c) {
    std::string out;
    for (const ScheduledGust& g : c.wind.gusts.scheduled) {
      if (!out.empty()) out += "; ";
      out += FormatDouble(g.start) + "," + FormatVec3(g.amplitude) + "," + FormatDouble(g.rise) +
             "," + FormatDouble(g.hold) + "," + FormatDouble(g.fall);
    }
    return out;
  };
  return p;
}

}  // namespace

void RegisterWindParams(ParamTable* t) {
  t->Add(DoubleParam("wind.speed", [](auto& c) -> auto& { return c.wind.mean.speed; }, 0.0, 100.0,
                     "m/s", "mean wind speed at wind.reference_height"));
  t->Add(DoubleParam("wind.reference_height",
                     [](auto& c) -> auto& { return c.wind.mean.reference_height; }, 0.1, 1000.0,
                     "m", "height of wind.speed (default 20 ft = 6.096 m: the W20)"));
  t->Add(DoubleParam("wind.direction", [](auto& c) -> auto& { return c.wind.mean.direction_deg; },
                     -360.0, 360.0, "deg",
                     "azimuth the wind blows toward, counter-clockwise from east (x)"));
  t->Add(EnumParam(
      "wind.shear", [](auto& c) -> auto& { return c.wind.mean.shear; },
      {ShearModel::kNone, ShearModel::kLog, ShearModel::kPower}, Name<ShearModel>,
      "wind shear with height: none, MIL-F-8785C log law, or power law"));
  t->Add(DoubleParam("wind.roughness", [](auto& c) -> auto& { return c.wind.mean.roughness_length; },
                     1e-4, 0.9, "m", "log-law roughness z0 (0.0457 m = 0.15 ft, terminal phases)"));
  t->Add(DoubleParam("wind.power_exponent",
                     [](auto& c) -> auto& { return c.wind.mean.power_exponent; }, 0.01, 1.0, "",
                     "power-law exponent"));

  // turbulence: the level switches it on or off, the model picks the spectrum
  {
    Param p = EnumParam(
        "wind.turbulence", [](auto& c) -> auto& { return c.wind.turbulence.intensity; },
        {TurbulenceIntensity::kLight, TurbulenceIntensity::kModerate, TurbulenceIntensity::kSevere,
         TurbulenceIntensity::kW20, TurbulenceIntensity::kMeanWind, TurbulenceIntensity::kDirect},
        Name<TurbulenceIntensity>,
        "turbulence level: none, MIL-spec light/moderate/severe (W20 15/30/45 kt), w20 "
        "(wind.turbulence_w20), mean_wind (W20 from the mean wind) or direct (sigma, length)");
    p.expected.replace(0, std::string("one of: ").size(), "one of: none, ");
    auto level = p.parse;
    p.parse = [level](ScenarioConfig& c, const std::string& s) {
      if (s == "none") {
        c.turbulence_on = false;
        return;
      }
      level(c, s);
      c.turbulence_on = true;
    };
    auto format = p.format;
    p.format = [format](const ScenarioConfig& c) {
      return c.turbulence_on ? format(c) : std::string("none");
    };
    t->Add(std::move(p));
  }
  t->Add(EnumParam(
      "wind.turbulence_model", [](auto& c) -> auto& { return c.turbulence_model; },
      {TurbulenceModel::kDryden, TurbulenceModel::kVonKarman}, Name<TurbulenceModel>,
      "turbulence spectrum"));
  t->Add(EnumParam(
      "wind.turbulence_form", [](auto& c) -> auto& { return c.wind.turbulence.form; },
      {TurbulenceForm::kMilF8785c, TurbulenceForm::kMilHdbk1797}, Name<TurbulenceForm>,
      "specification the spectra and scale lengths follow"));
  t->Add(DoubleParam("wind.turbulence_w20", [](auto& c) -> auto& { return c.wind.turbulence.w20; },
                     0.0, 100.0, "m/s", "W20 for wind.turbulence = w20"));
  t->Add(DoubleParam("wind.turbulence_height",
                     [](auto& c) -> auto& { return c.wind.turbulence.height; }, 0.1, 304.8, "m",
                     "height the low-altitude intensities and scale lengths are evaluated at"));
  t->Add(Vec3Param("wind.turbulence_sigma", [](auto& c) -> auto& { return c.wind.turbulence.sigma; },
                   0.0, 50.0, "m/s", "sigma_u,v,w for wind.turbulence = direct"));
  t->Add(Vec3Param("wind.turbulence_length",
                   [](auto& c) -> auto& { return c.wind.turbulence.length; }, 0.01, 1e4, "m",
                   "L_u,v,w for wind.turbulence = direct (in wind.turbulence_form's convention)"));
  t->Add(DoubleParam("wind.v_min", [](auto& c) -> auto& { return c.wind.turbulence.v_min; }, 0.01,
                     50.0, "m/s", "lower bound of the convection speed"));
  t->Add(EnumParam(
      "wind.v_eff", [](auto& c) -> auto& { return c.wind.turbulence.v_eff; },
      {ConvectionSpeed::kMean, ConvectionSpeed::kVehicle}, Name<ConvectionSpeed>,
      "frozen field convected at the mean wind (same series for every controller) or at the "
      "vehicle's air-relative speed"));
  t->Add(DoubleParam("wind.history", [](auto& c) -> auto& { return c.wind.turbulence.history; },
                     0.1, 1e4, "m", "length of frozen field kept downstream of the vehicle"));

  t->Add(ScheduledGustsParam());
  t->Add(DoubleParam("wind.gust_rate", [](auto& c) -> auto& { return c.wind.gusts.random.rate; },
                     0.0, 100.0, "1/s", "mean arrival rate of random gusts (Poisson; 0: none)"));
  t->Add(DoubleParam("wind.gust_begin", [](auto& c) -> auto& { return c.wind.gusts.random.begin; },
                     0.0, 1e6, "s", "first time a random gust may start"));
  t->Add(EnumParam(
      "wind.gust_amplitude",
      [](auto& c) -> auto& { return c.wind.gusts.random.amplitude_distribution; },
      {GustAmplitudeDistribution::kUniform, GustAmplitudeDistribution::kNormal},
      Name<GustAmplitudeDistribution>, "distribution of random gust amplitudes"));
  t->Add(DoubleParam("wind.gust_amplitude_min",
                     [](auto& c) -> auto& { return c.wind.gusts.random.amplitude_min; }, 0.0, 100.0,
                     "m/s", "uniform amplitude lower bound"));
  t->Add(DoubleParam("wind.gust_amplitude_max",
                     [](auto& c) -> auto& { return c.wind.gusts.random.amplitude_max; }, 0.0, 100.0,
                     "m/s", "uniform amplitude upper bound"));
  t->Add(DoubleParam("wind.gust_amplitude_mean",
                     [](auto& c) -> auto& { return c.wind.gusts.random.amplitude_mean; }, -100.0,
                     100.0, "m/s", "normal amplitude mean"));
  t->Add(DoubleParam("wind.gust_amplitude_std",
                     [](auto& c) -> auto& { return c.wind.gusts.random.amplitude_std; }, 0.0, 100.0,
                     "m/s", "normal amplitude standard deviation"));
  t->Add(EnumParam(
      "wind.gust_direction", [](auto& c) -> auto& { return c.wind.gusts.random.direction; },
      {GustDirection::kUniform, GustDirection::kAroundMean}, Name<GustDirection>,
      "azimuth of random gusts: uniform, or normal around the mean wind"));
  t->Add(DoubleParam("wind.gust_direction_spread",
                     [](auto& c) -> auto& { return c.wind.gusts.random.direction_spread_deg; }, 0.0,
                     180.0, "deg", "std of the azimuth for around_mean"));
  t->Add(DoubleParam("wind.gust_rise_min", [](auto& c) -> auto& { return c.wind.gusts.random.rise_min; },
                     0.0, 100.0, "s", "random gust rise time, lower bound"));
  t->Add(DoubleParam("wind.gust_rise_max", [](auto& c) -> auto& { return c.wind.gusts.random.rise_max; },
                     0.0, 100.0, "s", "random gust rise time, upper bound"));
  t->Add(DoubleParam("wind.gust_hold_max", [](auto& c) -> auto& { return c.wind.gusts.random.hold_max; },
                     0.0, 100.0, "s", "random gust plateau, upper bound (lower: 0)"));
  t->Add(DoubleParam("wind.gust_fall_min", [](auto& c) -> auto& { return c.wind.gusts.random.fall_min; },
                     0.0, 100.0, "s", "random gust fall time, lower bound"));
  t->Add(DoubleParam("wind.gust_fall_max", [](auto& c) -> auto& { return c.wind.gusts.random.fall_max; },
                     0.0, 100.0, "s", "random gust fall time, upper bound"));
}

}  // namespace deltabench::bench
