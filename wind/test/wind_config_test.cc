#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "wind/turbulence_parameters.h"
#include "wind/wind_config.h"

namespace deltabench::wind {
namespace {

std::string ErrorOf(const WindConfig& c) {
  try {
    Validate(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

WindConfig Dryden() {
  WindConfig c;
  c.turbulence.model = TurbulenceModel::kDryden;
  return c;
}

TEST(WindConfig, ParseNamesRoundTrip) {
  for (auto v : {ShearModel::kNone, ShearModel::kLog, ShearModel::kPower}) {
    EXPECT_EQ(ParseShearModel(ToString(v)), v);
  }
  for (auto v : {TurbulenceModel::kNone, TurbulenceModel::kDryden, TurbulenceModel::kVonKarman}) {
    EXPECT_EQ(ParseTurbulenceModel(ToString(v)), v);
  }
  for (auto v : {TurbulenceForm::kMilF8785c, TurbulenceForm::kMilHdbk1797}) {
    EXPECT_EQ(ParseTurbulenceForm(ToString(v)), v);
  }
  for (auto v :
       {TurbulenceIntensity::kLight, TurbulenceIntensity::kModerate, TurbulenceIntensity::kSevere,
        TurbulenceIntensity::kW20, TurbulenceIntensity::kMeanWind, TurbulenceIntensity::kDirect}) {
    EXPECT_EQ(ParseTurbulenceIntensity(ToString(v)), v);
  }
  for (auto v : {ConvectionSpeed::kMean, ConvectionSpeed::kVehicle}) {
    EXPECT_EQ(ParseConvectionSpeed(ToString(v)), v);
  }
  for (auto v : {GustAmplitudeDistribution::kUniform, GustAmplitudeDistribution::kNormal}) {
    EXPECT_EQ(ParseGustAmplitudeDistribution(ToString(v)), v);
  }
  for (auto v : {GustDirection::kUniform, GustDirection::kAroundMean}) {
    EXPECT_EQ(ParseGustDirection(ToString(v)), v);
  }
  EXPECT_EQ(ToString(TurbulenceModel::kVonKarman), "von_karman");
  EXPECT_EQ(ToString(TurbulenceForm::kMilHdbk1797), "mil_hdbk_1797");
}

TEST(WindConfig, UnknownNamesAreNamedWithTheChoices) {
  try {
    ParseTurbulenceModel("x");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown turbulence model 'x' (expected none, dryden, von_karman)");
  }
  try {
    ParseShearModel("cubic");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown shear 'cubic' (expected none, log, power)");
  }
  EXPECT_THROW(ParseTurbulenceForm("1797"), std::invalid_argument);
  EXPECT_THROW(ParseTurbulenceIntensity("strong"), std::invalid_argument);
  EXPECT_THROW(ParseConvectionSpeed("vehicle "), std::invalid_argument);
  EXPECT_THROW(ParseGustAmplitudeDistribution("gamma"), std::invalid_argument);
  EXPECT_THROW(ParseGustDirection("random"), std::invalid_argument);
}

TEST(WindConfig, ValidateNamesTheBadField) {
  EXPECT_EQ(ErrorOf(WindConfig{}), "");
  EXPECT_EQ(ErrorOf(Dryden()), "");

  WindConfig c;
  c.mean.speed = -1.0;
  EXPECT_EQ(ErrorOf(c),
            "key 'wind.speed' value '-1': expected a number in [0, 100] [m/s] (out of range)");
  c = WindConfig{};
  c.mean.shear = ShearModel::kLog;
  c.mean.roughness_length = 1.0;
  EXPECT_NE(ErrorOf(c).find("wind.roughness"), std::string::npos);
  c.mean.roughness_length = kRoughnessOther;
  c.mean.reference_height = 0.5;
  EXPECT_NE(ErrorOf(c).find("wind.reference_height"), std::string::npos);
  c = WindConfig{};
  c.mean.direction_deg = std::nan("");
  EXPECT_NE(ErrorOf(c).find("wind.direction"), std::string::npos);

  c = Dryden();
  c.turbulence.v_min = 0.0;
  EXPECT_EQ(ErrorOf(c),
            "key 'wind.v_min' value '0': expected a number in [0.01, 50] [m/s] (out of range)");
  c = Dryden();
  c.turbulence.height = 400.0;  // above the low-altitude model's 1000 ft, whatever the level
  EXPECT_EQ(ErrorOf(c), "key 'wind.turbulence_height' value '400': expected a number in [0.1, "
                        "304.8] [m] (out of range)");
  c.turbulence.intensity = TurbulenceIntensity::kDirect;
  EXPECT_NE(ErrorOf(c).find("key 'wind.turbulence_height'"), std::string::npos);
  c.turbulence.height = 5.0;
  EXPECT_EQ(ErrorOf(c), "");
  c.turbulence.sigma.y() = -0.1;
  EXPECT_EQ(ErrorOf(c), "key 'wind.turbulence_sigma' value '1,-0.1,1': expected three "
                        "comma-separated numbers x,y,z, each in [0, 50] [m/s] (out of range)");
  c.turbulence.sigma.y() = 0.1;
  c.turbulence.length.z() = 0.0;
  EXPECT_NE(ErrorOf(c).find("key 'wind.turbulence_length' value '20,20,0'"), std::string::npos);
  c = Dryden();
  c.turbulence.model = static_cast<TurbulenceModel>(7);
  EXPECT_EQ(ErrorOf(c), "wind: invalid turbulence model invalid(7)");
  c = Dryden();
  c.turbulence.intensity = TurbulenceIntensity::kW20;
  c.turbulence.w20 = -3.0;
  EXPECT_NE(ErrorOf(c).find("wind.turbulence_w20"), std::string::npos);
  c = Dryden();
  c.turbulence.history = 0.0;
  EXPECT_NE(ErrorOf(c).find("wind.history"), std::string::npos);

  c = WindConfig{};
  c.gusts.scheduled.resize(2);
  c.gusts.scheduled[1].rise = -1.0;
  EXPECT_EQ(ErrorOf(c), "key 'wind.gusts' value '0,0,0,0,1,0,1; 0,0,0,0,-1,0,1': expected gusts "
                        "'start,ax,ay,az,rise,hold,fall; ...' (7 numbers each, times >= 0) "
                        "(negative time)");
  c = WindConfig{};
  c.gusts.random.rate = 0.1;
  EXPECT_EQ(ErrorOf(c), "");
  // random gusts on, then one of their settings made bad at a time
  const struct {
    void (*make_bad)(RandomGustConfig&);
    const char* key;
  } bad_random_gusts[] = {
      {[](RandomGustConfig& g) {
         g.amplitude_min = 3.0;
         g.amplitude_max = 2.0;
       },
       "wind.gust_amplitude_min"},
      {[](RandomGustConfig& g) { g.rise_max = 0.1; }, "wind.gust_rise_min"},
      {[](RandomGustConfig& g) { g.elevation_max_deg = 95.0; }, "wind.gusts.random.elevation"},
      {[](RandomGustConfig& g) { g.end = 0.0; }, "wind.gust_begin"},
      {[](RandomGustConfig& g) { g.rate = -0.1; }, "wind.gust_rate"},
  };
  for (const auto& bad : bad_random_gusts) {
    c = WindConfig{};
    c.gusts.random.rate = 0.1;
    bad.make_bad(c.gusts.random);
    EXPECT_NE(ErrorOf(c).find(bad.key), std::string::npos) << bad.key;
  }
}

TEST(WindConfig, MeteorologicalDirection) {
  // from west -> toward east (0), from south -> toward north (90), from north -> 270
  EXPECT_DOUBLE_EQ(DirectionFromMeteorological(270.0), 0.0);
  EXPECT_DOUBLE_EQ(DirectionFromMeteorological(180.0), 90.0);
  EXPECT_DOUBLE_EQ(DirectionFromMeteorological(0.0), 270.0);
  EXPECT_DOUBLE_EQ(DirectionFromMeteorological(90.0), 180.0);
  EXPECT_DOUBLE_EQ(DirectionFromMeteorological(225.0), 45.0);  // from south-west
}

TEST(TurbulenceParameters, PresetsAreMilSpecKnots) {
  EXPECT_NEAR(PresetW20(TurbulenceIntensity::kLight), 7.716667, 1e-6);
  EXPECT_NEAR(PresetW20(TurbulenceIntensity::kModerate), 15.433333, 1e-6);
  EXPECT_NEAR(PresetW20(TurbulenceIntensity::kSevere), 23.15, 1e-9);
}

TEST(TurbulenceParameters, LowAltitudeTableOfTheWindNotes) {
  // wind-notes table: h, L_u, L_w, sigma_u/W20, sigma_w/W20 (rounded as printed)
  struct Row {
    double h, l_u, l_w, su, sw;
  };
  for (const Row& r : {Row{2.0, 23.1, 3.05, 0.196, 0.100}, Row{3.05, 23.1, 3.05, 0.196, 0.100},
                       Row{5.0, 36.6, 5.0, 0.194, 0.100}, Row{10.0, 67.4, 10.0, 0.189, 0.100}}) {
    const LowAltitudeTurbulence t = LowAltitudeMilF8785c(r.h, 10.0);
    EXPECT_NEAR(t.length(0), r.l_u, 0.05) << r.h;
    EXPECT_NEAR(t.length(1), r.l_u, 0.05) << r.h;
    EXPECT_NEAR(t.length(2), r.l_w, 0.005) << r.h;
    EXPECT_NEAR(t.sigma(0) / 10.0, r.su, 0.0005) << r.h;
    EXPECT_NEAR(t.sigma(1) / 10.0, r.su, 0.0005) << r.h;
    EXPECT_NEAR(t.sigma(2) / 10.0, r.sw, 1e-12) << r.h;
    // tau_u and tau_w at 2 m/s as printed
  }
  EXPECT_NEAR(LowAltitudeMilF8785c(5.0, 1.0).length(0) / 2.0, 18.3, 0.05);
  EXPECT_NEAR(LowAltitudeMilF8785c(10.0, 1.0).length(2) / 2.0, 5.0, 1e-9);
  // the formula itself at 100 ft, in feet
  const double k = 0.177 + 0.000823 * 100.0;
  const LowAltitudeTurbulence t = LowAltitudeMilF8785c(100.0 * kFoot, 20.0);
  EXPECT_NEAR(t.length(0), 100.0 / std::pow(k, 1.2) * kFoot, 1e-12);
  EXPECT_NEAR(t.length(2), 100.0 * kFoot, 1e-12);
  EXPECT_NEAR(t.sigma(0), 2.0 / std::pow(k, 0.4), 1e-12);
}

TEST(TurbulenceParameters, FormsDescribeTheSameSpectra) {
  WindConfig c = Dryden();
  c.turbulence.height = 5.0;
  c.turbulence.intensity = TurbulenceIntensity::kSevere;
  const TurbulenceParameters a = ResolveTurbulence(c);
  c.turbulence.form = TurbulenceForm::kMilHdbk1797;
  const TurbulenceParameters b = ResolveTurbulence(c);
  EXPECT_NEAR(a.w20, 23.15, 1e-9);
  EXPECT_EQ(a.filter_length, b.filter_length);
  EXPECT_EQ(a.sigma, b.sigma);
  // 1797 states L_v = L_u / 2 and L_w = h / 2
  EXPECT_NEAR(b.length(1), a.length(0) / 2.0, 1e-12);
  EXPECT_NEAR(b.length(2), 2.5, 1e-12);
  // direct lengths in the 1797 form are doubled for the filters (v, w only)
  c.turbulence.intensity = TurbulenceIntensity::kDirect;
  c.turbulence.length = Eigen::Vector3d(30.0, 15.0, 2.0);
  const TurbulenceParameters d = ResolveTurbulence(c);
  EXPECT_EQ(d.filter_length, Eigen::Vector3d(30.0, 30.0, 4.0));
  EXPECT_EQ(d.length, c.turbulence.length);
}

TEST(TurbulenceParameters, IntensityFromTheMeanWindAndConvectionSpeed) {
  WindConfig c = Dryden();
  c.mean.speed = 6.0;  // at 20 ft
  c.mean.shear = ShearModel::kLog;
  c.turbulence.intensity = TurbulenceIntensity::kMeanWind;
  c.turbulence.height = 3.0;
  const TurbulenceParameters p = ResolveTurbulence(c);
  EXPECT_NEAR(p.w20, 6.0, 1e-12);
  EXPECT_NEAR(p.sigma(2), 0.6, 1e-12);
  const double z0 = kRoughnessTerminal;
  EXPECT_NEAR(p.mean_speed, 6.0 * std::log(3.0 / z0) / std::log(kHeight20ft / z0), 1e-12);
  EXPECT_DOUBLE_EQ(p.convection_speed, p.mean_speed);
  c.mean.speed = 0.1;
  EXPECT_DOUBLE_EQ(ResolveTurbulence(c).convection_speed, 0.5);  // v_min
  c.turbulence.intensity = TurbulenceIntensity::kW20;
  c.turbulence.w20 = 12.0;
  EXPECT_NEAR(ResolveTurbulence(c).sigma(2), 1.2, 1e-12);
}

}  // namespace
}  // namespace deltabench::wind
