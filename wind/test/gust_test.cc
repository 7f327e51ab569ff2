#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "wind/discrete_gust.h"
#include "wind/wind_config.h"
#include "wind/wind_factory.h"

namespace deltabench::wind {
namespace {

double Formula(double tau, double rise, double hold, double fall) {
  // wind-notes: (V_m/2)(1 - cos(pi x / d_m)) up, plateau, symmetric ramp down
  if (tau < 0.0) return 0.0;
  if (tau <= rise) return 0.5 * (1.0 - std::cos(M_PI * tau / rise));
  if (tau <= rise + hold) return 1.0;
  if (tau <= rise + hold + fall)
    return 0.5 * (1.0 - std::cos(M_PI * (rise + hold + fall - tau) / fall));
  return 0.0;
}

TEST(Gust, ProfileIsOneMinusCosine) {
  const double rise = 1.5, hold = 0.7, fall = 0.4;
  for (int i = -100; i <= 3000; ++i) {
    const double tau = 0.001 * i;
    EXPECT_NEAR(GustProfile(tau, rise, hold, fall), Formula(tau, rise, hold, fall), 1e-9) << tau;
  }
  EXPECT_NEAR(GustProfile(0.75, rise, hold, fall), 0.5, 1e-12);  // half way up
  EXPECT_EQ(GustProfile(1.5, rise, hold, fall), 1.0);            // peak at the rise length
  EXPECT_LT(GustProfile(1.5 - 1e-6, rise, hold, fall), 1.0);
  EXPECT_NEAR(GustProfile(2.4, rise, hold, fall), 0.5, 1e-12);  // half way down
  EXPECT_EQ(GustProfile(2.6, rise, hold, fall), 0.0);
  // steps
  EXPECT_EQ(GustProfile(0.0, 0.0, 1.0, 0.0), 1.0);
  EXPECT_EQ(GustProfile(-1e-12, 0.0, 1.0, 0.0), 0.0);
  EXPECT_EQ(GustProfile(1.0, 0.0, 1.0, 0.0), 0.0);
}

TEST(Gust, ScheduledGustThroughTheFactory) {
  WindConfig c;
  ScheduledGust g;
  g.start = 2.0;
  g.amplitude = Eigen::Vector3d(3.0, -1.0, 0.5);
  g.rise = 1.5;
  g.hold = 0.7;
  g.fall = 0.4;
  c.gusts.scheduled.push_back(g);
  auto wind = MakeWindField(c, 0.001, 9);
  double peak = 0.0;
  double first_peak = -1.0;
  double max_err = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = 0.001 * k;
    wind->Advance(t, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const Eigen::Vector3d w = wind->VelocityAt(t, Eigen::Vector3d(1, 2, 3));
    max_err = std::max(max_err, (w - Formula(t - 2.0, 1.5, 0.7, 0.4) * g.amplitude).norm());
    if (w.norm() > peak + 1e-12) peak = w.norm();
    if (first_peak < 0.0 && std::abs(w.norm() - g.amplitude.norm()) < 1e-9) first_peak = t;
  }
  EXPECT_LT(max_err, 1e-9);
  EXPECT_NEAR(peak, g.amplitude.norm(), 1e-9);
  EXPECT_NEAR(first_peak - g.start, g.rise, 1e-9);  // rise length
}

TEST(Gust, OverlappingGustsAdd) {
  GustConfig c;
  ScheduledGust a;
  a.amplitude = Eigen::Vector3d(1, 0, 0);
  ScheduledGust b = a;
  b.start = 0.5;
  b.amplitude = Eigen::Vector3d(0, 2, 0);
  c.scheduled = {a, b};
  DiscreteGust gust(c, 0.0, RandomStream(1, 2));
  const double t = 1.2;
  const Eigen::Vector3d expected =
      GustProfile(t, 1, 0, 1) * a.amplitude + GustProfile(t - 0.5, 1, 0, 1) * b.amplitude;
  EXPECT_NEAR((gust.VelocityAt(t, Eigen::Vector3d::Zero()) - expected).norm(), 0.0, 1e-15);
}

TEST(Gust, RandomGustsArePoissonWithTheirRanges) {
  GustConfig c;
  c.random.rate = 0.5;
  c.random.amplitude_min = 1.0;
  c.random.amplitude_max = 3.0;
  c.random.direction = GustDirection::kAroundMean;
  c.random.direction_spread_deg = 10.0;
  c.random.elevation_min_deg = -5.0;
  c.random.elevation_max_deg = 5.0;
  c.random.begin = 10.0;
  const double duration = 4000.0;
  DiscreteGust gust(c, 60.0, RandomStream(3, 2));
  double max_err = 0.0;
  for (int k = 0; k <= 40000; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector3d w = gust.VelocityAt(t, Eigen::Vector3d::Zero());
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    for (const ScheduledGust& g : gust.random_gusts()) {
      expected += GustProfile(t - g.start, g.rise, g.hold, g.fall) * g.amplitude;
    }
    max_err = std::max(max_err, (w - expected).norm());
  }
  EXPECT_LT(max_err, 1e-12);
  const auto& gusts = gust.random_gusts();
  const double expected_count = 0.5 * (duration - 10.0);
  std::printf("[gust] %zu random gusts in %.0f s (expected %.0f +- %.0f)\n", gusts.size(),
              duration - 10.0, expected_count, 4.0 * std::sqrt(expected_count));
  EXPECT_NEAR(static_cast<double>(gusts.size()), expected_count, 4.0 * std::sqrt(expected_count));
  double mean_azimuth = 0.0;
  for (const ScheduledGust& g : gusts) {
    EXPECT_GE(g.start, 10.0);
    EXPECT_GE(g.amplitude.norm(), 1.0);
    EXPECT_LE(g.amplitude.norm(), 3.0);
    EXPECT_LE(std::abs(std::asin(g.amplitude.z() / g.amplitude.norm())), 5.0 * M_PI / 180 + 1e-12);
    EXPECT_GE(g.rise, 0.5);
    EXPECT_LE(g.rise, 2.0);
    EXPECT_LE(g.hold, 1.0);
    EXPECT_GE(g.fall, 0.5);
    mean_azimuth += std::atan2(g.amplitude.y(), g.amplitude.x()) * 180.0 / M_PI;
  }
  mean_azimuth /= static_cast<double>(gusts.size());
  EXPECT_NEAR(mean_azimuth, 60.0, 4.0 * 10.0 / std::sqrt(static_cast<double>(gusts.size())));
}

TEST(Gust, RandomGustsAreSeededAndArrivalsIgnoreShapeSettings) {
  GustConfig c;
  c.random.rate = 0.3;
  auto draw = [](const GustConfig& cfg, std::uint64_t seed) {
    DiscreteGust g(cfg, 0.0, RandomStream(seed, 2));
    g.VelocityAt(500.0, Eigen::Vector3d::Zero());
    return g.random_gusts();
  };
  const auto a = draw(c, 1);
  const auto b = draw(c, 1);
  const auto d = draw(c, 2);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].start, b[i].start);
    EXPECT_EQ(a[i].amplitude, b[i].amplitude);
  }
  ASSERT_GT(d.size(), 0u);
  EXPECT_NE(a[0].start, d[0].start);
  GustConfig normal = c;
  normal.random.amplitude_distribution = GustAmplitudeDistribution::kNormal;
  normal.random.rise_min = 3.0;
  normal.random.rise_max = 4.0;
  const auto e = draw(normal, 1);
  ASSERT_EQ(e.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(e[i].start, a[i].start);
}

}  // namespace
}  // namespace deltabench::wind
