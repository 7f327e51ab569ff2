#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "wind/composite_wind.h"
#include "wind/discrete_gust.h"
#include "wind/dryden_turbulence.h"
#include "wind/frozen_turbulence.h"
#include "wind/mean_wind.h"
#include "wind/test/wind_test_support.h"
#include "wind/turbulence_parameters.h"
#include "wind/wind_factory.h"
#include "wind/wind_series.h"

namespace deltabench::wind {
namespace {

WindConfig Full() {
  WindConfig c;
  c.mean.speed = 4.0;
  c.mean.direction_deg = 30.0;
  c.mean.shear = ShearModel::kLog;
  c.turbulence.model = TurbulenceModel::kDryden;
  c.turbulence.intensity = TurbulenceIntensity::kModerate;
  c.gusts.random.rate = 0.2;
  ScheduledGust g;
  g.start = 3.0;
  g.amplitude = Eigen::Vector3d(0.0, 2.0, 0.0);
  c.gusts.scheduled.push_back(g);
  return c;
}

std::vector<Eigen::Vector3d> Series(const WindConfig& c, double dt, std::uint64_t seed, int n,
                                    const Eigen::Vector3d& p) {
  const auto s = RecordWind(c, dt, seed, n * dt, FixedPoint(p));
  std::vector<Eigen::Vector3d> w;
  for (const auto& x : s) w.push_back(x.w_W);
  return w;
}

using test::SameBytes;

double MaxDiff(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double m = 0.0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
  return m;
}

TEST(WindField, SameSeedSameBytesDifferentSeedDifferent) {
  const Eigen::Vector3d p(0.3, -0.2, 2.0);
  const auto a = Series(Full(), 0.002, 42, 20000, p);
  const auto b = Series(Full(), 0.002, 42, 20000, p);
  const auto c = Series(Full(), 0.002, 43, 20000, p);
  EXPECT_TRUE(SameBytes(a, b));
  // sigma_w = 1.54 m/s for moderate turbulence: different seeds differ by about that
  EXPECT_GT(MaxDiff(a, c), 1.0);
}

TEST(WindField, ComponentsUseIndependentStreams) {
  // the turbulence series does not change when the gusts change, and vice versa
  const Eigen::Vector3d p(0.0, 0.0, 2.0);
  WindConfig turb = Full();
  turb.mean.speed = 0.0;
  turb.gusts = GustConfig{};
  WindConfig both = Full();
  both.mean.speed = 0.0;
  WindConfig gusts_only = both;
  gusts_only.turbulence.model = TurbulenceModel::kNone;
  WindConfig other_gusts = both;
  other_gusts.gusts.random.rate = 1.0;
  other_gusts.gusts.random.amplitude_max = 5.0;
  WindConfig other_gusts_only = other_gusts;
  other_gusts_only.turbulence.model = TurbulenceModel::kNone;
  const auto t = Series(turb, 0.01, 7, 5000, p);
  const auto b = Series(both, 0.01, 7, 5000, p);
  const auto g = Series(gusts_only, 0.01, 7, 5000, p);
  const auto b2 = Series(other_gusts, 0.01, 7, 5000, p);
  const auto g2 = Series(other_gusts_only, 0.01, 7, 5000, p);
  double err = 0.0, err2 = 0.0, gust_size = 0.0;
  for (size_t i = 0; i < t.size(); ++i) {
    err = std::max(err, (b[i] - g[i] - t[i]).norm());
    err2 = std::max(err2, (b2[i] - g2[i] - t[i]).norm());
    gust_size = std::max(gust_size, g2[i].norm());
  }
  EXPECT_LT(err, 1e-12);
  EXPECT_LT(err2, 1e-12);
  EXPECT_GT(gust_size, 1.0);  // the gusts were really there
}

TEST(WindField, TwoControllersMeetTheSameWindAtFixedPoints) {
  // default v_eff = mean: the vehicle's trajectory (after the common start) changes nothing
  const WindConfig c = Full();
  auto a = MakeWindField(c, 0.005, 11);
  auto b = MakeWindField(c, 0.005, 11);
  const Eigen::Vector3d start(0.0, 0.0, 2.0);
  const std::vector<Eigen::Vector3d> probes = {start, Eigen::Vector3d(1.0, 0.5, 2.0),
                                               Eigen::Vector3d(-0.5, 0.2, 1.5)};
  bool same = true;
  double diff_vehicle_mode = 0.0;
  WindConfig cv = c;
  cv.turbulence.v_eff = ConvectionSpeed::kVehicle;
  auto av = MakeWindField(cv, 0.005, 11);
  auto bv = MakeWindField(cv, 0.005, 11);
  for (int k = 0; k < 4000; ++k) {
    const double t = 0.005 * k;
    // controller A hovers, controller B wanders
    const Eigen::Vector3d pa = start;
    const Eigen::Vector3d pb = start + Eigen::Vector3d(0.5 * std::sin(t), 0.3 * t / 20.0, 0.1);
    const Eigen::Vector3d vb(0.5 * std::cos(t), 0.015, 0.0);
    a->Advance(t, pa, Eigen::Vector3d::Zero());
    b->Advance(t, pb, vb);
    av->Advance(t, pa, Eigen::Vector3d::Zero());
    bv->Advance(t, pb, vb);
    for (const auto& p : probes) {
      const Eigen::Vector3d wa = a->VelocityAt(t, p);
      const Eigen::Vector3d wb = b->VelocityAt(t, p);
      same = same && std::memcmp(wa.data(), wb.data(), sizeof(double) * 3) == 0;
      diff_vehicle_mode =
          std::max(diff_vehicle_mode, (av->VelocityAt(t, p) - bv->VelocityAt(t, p)).norm());
    }
  }
  EXPECT_TRUE(same);
  // with v_eff = vehicle the series depend on the trajectory (documented)
  EXPECT_GT(diff_vehicle_mode, 0.1);
}

class FrozenField : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = test::DirectTurbulenceToward30Deg(4.0);
    config_.turbulence.model = TurbulenceModel::kDryden;
  }
  std::unique_ptr<DrydenTurbulence> Make(double dt, std::uint64_t seed = 5) {
    FrozenFieldOptions o;
    o.mode = config_.turbulence.v_eff;
    o.v_min = config_.turbulence.v_min;
    o.history = config_.turbulence.history;
    o.physics_dt = dt;
    return std::make_unique<DrydenTurbulence>(ResolveTurbulence(config_),
                                              MeanWindProfile(config_.mean), o,
                                              RandomStream(seed, 2).Derive(1));
  }
  WindConfig config_;
};

TEST_F(FrozenField, DelayAlongTheMeanWindIsDistanceOverSpeed) {
  const double dt = 0.01;
  auto f = Make(dt);
  const double step = f->grid_step();
  EXPECT_DOUBLE_EQ(step, 4.0 * dt);
  const Eigen::Vector3d along = MeanWindProfile(config_.mean).along_W();
  const Eigen::Vector3d across = MeanWindProfile(config_.mean).across_W();
  const Eigen::Vector3d p0(2.0, 1.0, 2.0);
  const int delay_ticks = 37;
  const Eigen::Vector3d p_down = p0 + delay_ticks * step * along;  // 1.48 m downstream
  const Eigen::Vector3d p_mid = p0 + (10.5 * step) * along;        // between grid points
  const Eigen::Vector3d p_up = p0 - 0.6 * along;                   // upstream: sees the future
  const Eigen::Vector3d p_side = p0 + 0.7 * across + Eigen::Vector3d(0, 0, 0.5);
  std::vector<Eigen::Vector3d> ref, down, mid, up, side;
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    f->Advance(t, p0, Eigen::Vector3d::Zero());
    ref.push_back(f->VelocityAt(t, p0));
    down.push_back(f->VelocityAt(t, p_down));
    mid.push_back(f->VelocityAt(t, p_mid));
    up.push_back(f->VelocityAt(t, p_up));
    side.push_back(f->VelocityAt(t, p_side));
  }
  const int up_ticks = static_cast<int>(std::lround(0.6 / step));  // 15
  double e_down = 0, e_mid = 0, e_up = 0, e_side = 0;
  for (int k = delay_ticks + 1; k + up_ticks < n; ++k) {
    e_down = std::max(e_down, (down[k] - ref[k - delay_ticks]).norm());
    e_mid = std::max(e_mid, (mid[k] - 0.5 * (ref[k - 10] + ref[k - 11])).norm());
    e_up = std::max(e_up, (up[k] - ref[k + up_ticks]).norm());
    e_side = std::max(e_side, (side[k] - ref[k]).norm());
  }
  EXPECT_LT(e_down, 1e-12);  // delay = 1.48 m / 4 m/s = 0.37 s = 37 ticks
  EXPECT_LT(e_mid, 1e-12);   // linear interpolation between grid samples
  EXPECT_LT(e_up, 1e-12);
  EXPECT_LT(e_side, 1e-12);  // no decorrelation across the wind (documented limit)
  EXPECT_GT((ref[100] - ref[100 - delay_ticks]).norm(), 1e-3);  // the delay is visible
}

TEST_F(FrozenField, CalmAirConvectsAtVmin) {
  config_.mean.speed = 0.0;
  auto f = Make(0.01);
  EXPECT_DOUBLE_EQ(f->convection_speed(), 0.5);
  f->Advance(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d along = MeanWindProfile(config_.mean).along_W();
  EXPECT_NEAR(f->CoordinateOf(2.0, 0.1 * along), 0.5 * 2.0 - 0.1, 1e-12);
}

TEST_F(FrozenField, VehicleModeAdvancesWithAirRelativeSpeed) {
  config_.turbulence.v_eff = ConvectionSpeed::kVehicle;
  auto f = Make(0.01);
  // flying at 3 m/s against a 4 m/s wind along +u: relative speed 7 m/s
  const Eigen::Vector3d along = MeanWindProfile(config_.mean).along_W();
  const Eigen::Vector3d v = -3.0 * along;
  for (int k = 0; k <= 100; ++k) f->Advance(k * 0.01, k * 0.01 * v, v);
  const Eigen::Vector3d p = 100 * 0.01 * v;
  EXPECT_NEAR(f->CoordinateOf(1.0, p), 7.0, 1e-12);
  // a point 0.2 m ahead of the vehicle (upwind) is reached later: larger coordinate
  EXPECT_NEAR(f->CoordinateOf(1.0, p - 0.2 * along), 7.2, 1e-12);
  // hovering in still air: v_min
  config_.mean.speed = 0.0;
  auto g = Make(0.01);
  for (int k = 0; k <= 100; ++k)
    g->Advance(k * 0.01, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(g->CoordinateOf(1.0, Eigen::Vector3d::Zero()), 0.5, 1e-12);
}

TEST_F(FrozenField, StartsFromTheStationaryDistribution) {
  // the first sample across seeds has the full variance (a zero start would give 0)
  double s2[3] = {0, 0, 0};
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    auto f = Make(0.05, 100 + static_cast<std::uint64_t>(i));
    f->Advance(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const Eigen::Vector3d uvw = f->ComponentsAt(f->CoordinateOf(0.0, Eigen::Vector3d::Zero()));
    for (int c = 0; c < 3; ++c) s2[c] += uvw(c) * uvw(c);
  }
  for (int c = 0; c < 3; ++c) {
    const double sigma = config_.turbulence.sigma(c);
    const double ratio = s2[c] / n / (sigma * sigma);
    EXPECT_NEAR(ratio, 1.0, 4.0 * std::sqrt(2.0 / n)) << c;
  }
}

TEST_F(FrozenField, HistoryLimitsAndInvalidCoordinates) {
  config_.turbulence.history = 2.0;
  auto f = Make(0.01);
  f->Advance(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (int k = 1; k <= 500; ++k)
    f->Advance(k * 0.01, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d along = MeanWindProfile(config_.mean).along_W();
  // 3 m and 5 m downstream are both beyond the 2 m history: the oldest kept sample
  const Eigen::Vector3d a = f->VelocityAt(5.0, 3.0 * along);
  const Eigen::Vector3d b = f->VelocityAt(5.0, 5.0 * along);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(f->VelocityAt(5.0, Eigen::Vector3d::Constant(std::nan(""))).array().isNaN().all());
  // a jump far ahead restarts from the stationary distribution instead of generating it all
  const Eigen::Vector3d far = f->VelocityAt(1e9, Eigen::Vector3d::Zero());
  EXPECT_TRUE(far.allFinite());
}

// Across seeds, the value just after a far jump has the stationary variance sigma^2 per
// component (a restart from rest would give about 0; carrying on from the old state would
// still pass, so the old value is also checked to be forgotten). With n independent zero-mean
// normal samples, sum(x^2) / sigma^2 is chi-square with n degrees of freedom: mean n, standard
// deviation sqrt(2 n); the bound is 4 of those (two-sided, p ~ 6e-5 per component), i.e. a
// ratio within 1 +- 4 sqrt(2 / n) (+-0.126 for n = 2000). The correlation with the value
// before the jump must be within 4 / sqrt(n) (its standard error) of 0.
TEST_F(FrozenField, FarJumpRestartsFromTheStationaryDistribution) {
  config_.turbulence.history = 2.0;
  const Eigen::Vector3d along = MeanWindProfile(config_.mean).along_W();
  const Eigen::Vector3d across = MeanWindProfile(config_.mean).across_W();
  const int n = 2000;
  Eigen::Vector3d s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d cross = Eigen::Vector3d::Zero();
  Eigen::Vector3d before2 = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    auto f = Make(0.01, 500 + static_cast<std::uint64_t>(i));
    f->Advance(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const Eigen::Vector3d w0 = f->VelocityAt(0.0, Eigen::Vector3d::Zero());
    const Eigen::Vector3d w = f->VelocityAt(1e9, Eigen::Vector3d::Zero());
    const Eigen::Vector3d uvw(w.dot(along), w.dot(across), w.z());
    const Eigen::Vector3d uvw0(w0.dot(along), w0.dot(across), w0.z());
    s2 += uvw.cwiseProduct(uvw);
    cross += uvw.cwiseProduct(uvw0);
    before2 += uvw0.cwiseProduct(uvw0);
  }
  for (int c = 0; c < 3; ++c) {
    const double sigma = config_.turbulence.sigma(c);
    const double ratio = s2(c) / n / (sigma * sigma);
    const double correlation = cross(c) / std::sqrt(s2(c) * before2(c));
    std::printf("after the jump, component %d: var/sigma^2 %.4f, correlation with before %.4f\n", c,
                ratio, correlation);
    EXPECT_NEAR(ratio, 1.0, 4.0 * std::sqrt(2.0 / n)) << c;
    EXPECT_NEAR(correlation, 0.0, 4.0 / std::sqrt(n)) << c;
  }
}

// the many-point query gives VelocityAt's values bit for bit, for every model and both
// convection modes (two fields of the same seed: one asked point by point, one at once)
TEST(WindField, ManyPointQueryMatchesPointQueries) {
  for (const TurbulenceModel model : {TurbulenceModel::kDryden, TurbulenceModel::kVonKarman}) {
    for (const ConvectionSpeed mode : {ConvectionSpeed::kMean, ConvectionSpeed::kVehicle}) {
      WindConfig c = Full();
      c.turbulence.model = model;
      c.turbulence.v_eff = mode;
      std::vector<Eigen::Vector3d> offsets(9);
      for (std::size_t i = 0; i < offsets.size(); ++i) {
        const auto d = static_cast<double>(i);
        offsets[i] = Eigen::Vector3d(0.1 * d, -0.05, -0.02 * d);
      }
      double worst = 0.0;
      ASSERT_NO_FATAL_FAILURE(test::ExpectManyPointQueryMatches(
          c, 0.001, 7, 5000,
          [](double t) { return Eigen::Vector3d(0.5 * t, 0.1 * std::sin(t), 1.5); },
          [](double t) { return Eigen::Vector3d(0.5, 0.1 * std::cos(t), 0.0); }, offsets, &worst));
      EXPECT_EQ(worst, 0.0);
    }
  }
}

TEST(WindFactory, ComposesTheConfiguredComponents) {
  auto calm = MakeWindField(WindConfig{}, 0.001, 1);
  EXPECT_EQ(calm->components().size(), 0u);
  EXPECT_EQ(calm->VelocityAt(1.0, Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d::Zero());
  auto full = MakeWindField(Full(), 0.001, 1);
  ASSERT_EQ(full->components().size(), 3u);
  EXPECT_EQ(full->components().name(0), "mean");
  EXPECT_EQ(full->components().name(1), "turbulence");
  EXPECT_EQ(full->components().name(2), "gusts");
  EXPECT_NE(dynamic_cast<DrydenTurbulence*>(full->components().Find("turbulence")), nullptr);
  WindConfig vk = Full();
  vk.turbulence.model = TurbulenceModel::kVonKarman;
  EXPECT_EQ(
      dynamic_cast<DrydenTurbulence*>(MakeWindField(vk, 0.001, 1)->components().Find("turbulence")),
      nullptr);
  // the sum is the sum of the parts
  for (int k = 0; k < 5000; ++k) {
    const double t = 0.001 * k;
    full->Advance(t, Eigen::Vector3d(0, 0, 2), Eigen::Vector3d::Zero());
  }
  const Eigen::Vector3d p(0.1, 0.2, 1.0);
  Eigen::Vector3d parts = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < full->components().size(); ++i)
    parts += full->components().component(i).VelocityAt(5.0, p);
  EXPECT_LT((full->VelocityAt(5.0, p) - parts).norm(), 1e-14);
  EXPECT_NEAR(full->components().Find("mean")->VelocityAt(5.0, p).norm(),
              MeanWindProfile(Full().mean).SpeedAt(1.0), 1e-15);
  // bad inputs throw, naming the field
  EXPECT_THROW(MakeWindField(Full(), 0.0, 1), std::invalid_argument);
  WindConfig bad = Full();
  bad.turbulence.v_min = -1.0;
  EXPECT_THROW(MakeWindField(bad, 0.001, 1), std::invalid_argument);
  WindConfig huge = Full();
  huge.turbulence.history = 1e5;
  try {
    MakeWindField(huge, 1e-4, 1);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wind.history"), std::string::npos);
  }
}

TEST(WindSeries, RecordsLikeThePhysicsLoopAndWritesCsv) {
  const WindConfig c = Full();
  const auto path = StraightLine(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0.5, 0, 0));
  const auto s = RecordWind(c, 0.01, 3, 1.0, path, 10);
  ASSERT_EQ(s.size(), 10u);
  auto f = MakeWindField(c, 0.01, 3);
  for (int k = 0; k < 100; ++k) {
    const double t = k * 0.01;
    const ProbeState ps = path(t);
    f->Advance(t, ps.p_W, ps.v_W);
    const Eigen::Vector3d w = f->VelocityAt(t, ps.p_W);
    if (k % 10 == 0) {
      EXPECT_EQ(s[static_cast<size_t>(k / 10)].w_W, w);
      EXPECT_EQ(s[static_cast<size_t>(k / 10)].p_W, ps.p_W);
    }
  }
  std::ostringstream out;
  WriteWindCsv(out, {WindSample{0.5, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.25, -1, 1e-3)}});
  EXPECT_EQ(out.str(),
            "t_s,x_m,y_m,z_m,wind_x_mps,wind_y_mps,wind_z_mps\n0.5,1,2,3,0.25,-1,0.001\n");
  EXPECT_THROW(RecordWind(c, 0.01, 1, -1.0, path), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::wind
