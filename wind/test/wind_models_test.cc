// Every wind model the factory builds (wind::ModelNames()) through the same checks: its
// components are ones whose statistics the suite knows, same seed same values, different
// seed different values (a deterministic model: the same), the many-point query equals the
// point query bit for bit, and the mean and variance across seeds match the configured
// values within a stated bound.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "wind/shaping_filter.h"
#include "wind/test/wind_test_support.h"
#include "wind/wind_config.h"
#include "wind/wind_factory.h"

namespace deltabench::wind {
namespace {

constexpr double kDt = 0.05;  // s, the physics tick the fields are advanced at

/// The settings every model is cut from (ModelConfig): a 5 m/s log-shear mean wind toward
/// 30°, turbulence given directly, random gusts at 1/s with the default shapes (amplitude
/// uniform in [0, 2] m/s, azimuth uniform, elevation 0, rise and fall uniform in [0.5, 2] s,
/// hold uniform in [0, 1] s).
WindConfig Settings() {
  WindConfig c = test::DirectTurbulenceToward30Deg(5.0);
  c.mean.shear = ShearModel::kLog;
  c.turbulence.history = 2.0;  // m, short: each field generates it from its stationary start
  c.gusts.random.rate = 1.0;
  return c;
}

/// First two moments of the wind at one point: the mean [m/s, W] and the variance
/// [(m/s)^2] along the mean wind's axes (along, across to its left, up).
struct Moments {
  Eigen::Vector3d mean_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d variance{Eigen::Vector3d::Zero()};
};

/// The unit vectors along, across (to the left of) and above the mean wind direction.
Eigen::Matrix3d MeanWindAxes(const WindConfig& c) {
  const double a = c.mean.direction_deg * M_PI / 180.0;
  Eigen::Matrix3d axes;
  axes.col(0) = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  axes.col(1) = Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0);
  axes.col(2) = Eigen::Vector3d::UnitZ();
  return axes;
}

/// The moments the configuration states at height z [m], from the formulas, independent of
/// the components' code:
/// - mean wind: the MIL-F-8785C log law u(z) = u_ref ln(z / z0) / ln(z_ref / z0), toward
///   (cos, sin, 0) of the direction; no variance;
/// - turbulence: zero mean, variance sigma^2 times that of the unit-sigma shaping filter
///   (1 for Dryden; for von Karman the rational filter's c/pi int |R(jx)|^2 dx, which
///   shaping_filter_test ties to the spectrum);
/// - random gusts, a Poisson shot noise of rate r (Campbell's theorem): mean r E[A d] E[int g]
///   (0 for a uniform azimuth), variance per horizontal axis r E[A^2] E[cos^2] E[int g^2]
///   with E[cos^2] = 1/2 and int g^2 = 3 rise / 8 + hold + 3 fall / 8 for the 1 - cosine
///   shape; stationary once every gust that started before `begin` would have ended.
/// The sum of independent components adds means and variances.
Moments Configured(const WindConfig& c, double z) {
  Moments m;
  if (c.mean.speed > 0.0) {
    double speed = c.mean.speed;
    if (c.mean.shear == ShearModel::kLog) {
      const double z0 = c.mean.roughness_length;
      speed *= std::log(std::max(z, 3.0 * kFoot) / z0) / std::log(c.mean.reference_height / z0);
    } else {
      EXPECT_EQ(c.mean.shear, ShearModel::kNone) << "no formula here for this shear";
    }
    m.mean_W = speed * MeanWindAxes(c).col(0);
  }
  if (c.turbulence.model != TurbulenceModel::kNone) {
    EXPECT_EQ(c.turbulence.intensity, TurbulenceIntensity::kDirect);
    const bool dryden = c.turbulence.model == TurbulenceModel::kDryden;
    const RationalShape u = dryden ? DrydenShapeU() : VonKarmanShapeU();
    const RationalShape vw = dryden ? DrydenShapeVW() : VonKarmanShapeVW();
    const double unit_u = ShapingFilter(u, 1.0, 1.0, 1.0).variance();
    const double unit_vw = ShapingFilter(vw, 1.0, 1.0, 1.0).variance();
    const Eigen::Vector3d s = c.turbulence.sigma;
    m.variance +=
        Eigen::Vector3d(unit_u * s.x() * s.x(), unit_vw * s.y() * s.y(), unit_vw * s.z() * s.z());
  }
  const RandomGustConfig& g = c.gusts.random;
  EXPECT_TRUE(c.gusts.scheduled.empty());
  if (g.rate > 0.0) {
    EXPECT_EQ(g.amplitude_distribution, GustAmplitudeDistribution::kUniform);
    EXPECT_EQ(g.direction, GustDirection::kUniform);
    EXPECT_EQ(g.elevation_max_deg, 0.0);
    const double a2 = (g.amplitude_min * g.amplitude_min + g.amplitude_min * g.amplitude_max +
                       g.amplitude_max * g.amplitude_max) /
                      3.0;
    const double g2 = 3.0 / 8.0 * 0.5 * (g.rise_min + g.rise_max) +
                      0.5 * (g.hold_min + g.hold_max) + 3.0 / 8.0 * 0.5 * (g.fall_min + g.fall_max);
    const double horizontal = g.rate * a2 * 0.5 * g2;
    m.variance += Eigen::Vector3d(horizontal, horizontal, 0.0);
  }
  return m;
}

/// A time [s] from which the wind of `c` is stationary: the turbulence starts from its
/// stationary distribution, random gusts are once the longest possible gust that started
/// before `begin` would have ended.
double StationaryFrom(const WindConfig& c) {
  const RandomGustConfig& g = c.gusts.random;
  return g.rate > 0.0 ? g.begin + g.rise_max + g.hold_max + g.fall_max : 0.0;
}

/// The series a probe flying a slow curve meets over `n` ticks, and the wind at a fixed
/// offset from it, as the physics loop asks for it (Advance, then the queries of the tick).
std::vector<Eigen::Vector3d> Series(const WindConfig& c, std::uint64_t seed, int n) {
  auto f = MakeWindField(c, kDt, seed);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    const Eigen::Vector3d p(0.4 * std::sin(0.5 * t), 0.1 * t, 1.5 + 0.3 * std::cos(t));
    const Eigen::Vector3d v(0.2 * std::cos(0.5 * t), 0.1, -0.3 * std::sin(t));
    f->Advance(t, p, v);
    out.push_back(f->VelocityAt(t, p));
    out.push_back(f->VelocityAt(t, p + Eigen::Vector3d(0.5, -0.3, 0.7)));
  }
  return out;
}

using test::SameBytes;

class EveryWindModel : public ::testing::TestWithParam<std::string> {
 protected:
  [[nodiscard]] WindConfig Config() const { return ModelConfig(GetParam(), Settings()); }
};

TEST_P(EveryWindModel, BuildsComponentsWhoseStatisticsAreKnown) {
  auto f = MakeWindField(Config(), kDt, 1);
  ASSERT_GT(f->components().size(), 0u) << "the model adds nothing";
  const std::set<std::string> known = {"mean", "turbulence", "gusts"};
  for (std::size_t i = 0; i < f->components().size(); ++i) {
    EXPECT_TRUE(known.count(f->components().name(i)))
        << "component '" << f->components().name(i) << "' has no configured moments here";
  }
  const std::size_t expected = GetParam() == "composite" ? 3u
                               : GetParam() == "mean"    ? 1u
                               : GetParam() == "gusts"   ? 1u
                                                         : 2u;
  EXPECT_EQ(f->components().size(), expected);
}

TEST_P(EveryWindModel, SameSeedSameValues) {
  const auto a = Series(Config(), 42, 1000);
  const auto b = Series(Config(), 42, 1000);
  EXPECT_TRUE(SameBytes(a, b));
}

TEST_P(EveryWindModel, DifferentSeedDifferentValuesUnlessDeterministic) {
  const WindConfig c = Config();
  const auto a = Series(c, 42, 1000);
  const auto b = Series(c, 43, 1000);
  const double sigma = std::sqrt(Configured(c, 1.5).variance.sum());
  if (sigma == 0.0) {
    // nothing random: the seed must not change a single bit
    EXPECT_TRUE(SameBytes(a, b));
    return;
  }
  double diff = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) diff = std::max(diff, (a[i] - b[i]).norm());
  // two independent realisations over 20 s differ by about sqrt(2) sigma somewhere
  std::printf("[%s] seeds 42 vs 43: largest difference %.3f m/s (sigma %.3f m/s)\n",
              GetParam().c_str(), diff, sigma);
  EXPECT_GT(diff, 0.5 * sigma);
}

TEST_P(EveryWindModel, ManyPointQueryEqualsPointQueries) {
  // spread along, across and up: the sheared, frozen and uniform parts all vary
  std::vector<Eigen::Vector3d> offsets(7);
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    const auto d = static_cast<double>(i);
    offsets[i] = Eigen::Vector3d(0.4 * d - 1.0, 0.3 * d, 0.25 * d - 0.5);
  }
  test::ExpectManyPointQueryMatches(
      Config(), kDt, 7, 1000,
      [](double t) { return Eigen::Vector3d(0.3 * t, -0.1 * t, 1.0 + 0.2 * std::sin(t)); },
      [](double t) { return Eigen::Vector3d(0.3, -0.1, 0.2 * std::cos(t)); }, offsets);
}

// One sample per seed (so the samples are independent) at a fixed point and a time at which
// the wind is stationary. Bound: 4 standard errors of the estimate (CLT), with the standard
// error of the mean s / sqrt(n) and of the variance sqrt((m4 - s^4) / n) from the samples'
// own fourth central moment m4 (sqrt(2 / n) sigma^2 for a normal; gusts are not normal).
// A deterministic model must give its configured value in every seed to round-off.
TEST_P(EveryWindModel, MeanAndVarianceAcrossSeedsMatchTheConfiguration) {
  const WindConfig c = Config();
  const Eigen::Vector3d p(0.3, -0.2, 2.0);
  const Moments expected = Configured(c, p.z());
  const Eigen::Matrix3d axes = MeanWindAxes(c);
  const int n = 4000;
  const int ticks = static_cast<int>(std::ceil(StationaryFrom(c) / kDt));
  const double t = ticks * kDt;
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i < n; ++i) {
    auto f = MakeWindField(c, kDt, 1000 + static_cast<std::uint64_t>(i));
    // anchored at the probe: there the frozen field's samples at the ticks are its grid
    f->Advance(0.0, p, Eigen::Vector3d::Zero());
    f->Advance(t, p, Eigen::Vector3d::Zero());
    samples.push_back(f->VelocityAt(t, p));
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& w : samples) mean += w;
  mean /= n;
  Eigen::Vector3d m2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d m4 = Eigen::Vector3d::Zero();
  Eigen::Vector3d m2_W = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& w : samples) {
    const Eigen::Vector3d d = axes.transpose() * (w - mean);  // along, across, up
    m2 += d.cwiseProduct(d);
    m4 += d.cwiseProduct(d).cwiseProduct(d).cwiseProduct(d);
    m2_W += (w - mean).cwiseProduct(w - mean);
  }
  m2 /= n;
  m4 /= n;
  m2_W /= n;
  const Eigen::Vector3d variance = m2 * n / (n - 1.0);
  Eigen::Vector3d se_variance;
  for (int a = 0; a < 3; ++a) se_variance(a) = std::sqrt(std::max(m4(a) - m2(a) * m2(a), 0.0) / n);
  std::printf(
      "[%s] %d seeds: mean (%.4f, %.4f, %.4f) vs (%.4f, %.4f, %.4f) m/s; variance "
      "along/across/up (%.4f, %.4f, %.4f) vs (%.4f, %.4f, %.4f) (m/s)^2, standard "
      "error (%.4f, %.4f, %.4f)\n",
      GetParam().c_str(), n, mean.x(), mean.y(), mean.z(), expected.mean_W.x(), expected.mean_W.y(),
      expected.mean_W.z(), variance.x(), variance.y(), variance.z(), expected.variance.x(),
      expected.variance.y(), expected.variance.z(), se_variance.x(), se_variance.y(),
      se_variance.z());
  for (int a = 0; a < 3; ++a) {
    const double se_mean = std::sqrt(m2_W(a) / n);
    EXPECT_NEAR(mean(a), expected.mean_W(a), 4.0 * se_mean + 1e-12) << "mean, axis " << a;
    EXPECT_NEAR(variance(a), expected.variance(a), 4.0 * se_variance(a) + 1e-24)
        << "variance, axis " << a;
  }
  // the bounds are not vacuous: a random model's variance is resolved to better than 15 %
  if (expected.variance.sum() > 0.0) {
    for (int a = 0; a < 2; ++a) {
      EXPECT_LT(4.0 * se_variance(a), 0.15 * expected.variance(a)) << a;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(WindModels, EveryWindModel, ::testing::ValuesIn(ModelNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(WindModels, UnknownModelIsNamedWithTheChoices) {
  try {
    (void)ModelConfig("karman", Settings());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown model 'karman' (expected mean dryden "
                                         "von_karman gusts composite)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace deltabench::wind
