#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "wind/mean_wind.h"
#include "wind/wind_config.h"

namespace deltabench::wind {
namespace {

TEST(MeanWind, LogShearIsMilF8785c) {
  for (double z0 : {kRoughnessTerminal, kRoughnessOther}) {
    MeanWindConfig c;
    c.speed = 7.0;  // W20
    c.shear = ShearModel::kLog;
    c.roughness_length = z0;
    const MeanWindProfile p(c);
    for (double h : {0.9144, 1.0, 2.0, kHeight20ft, 10.0, 100.0, 300.0}) {
      const double expected = 7.0 * std::log(h / z0) / std::log(kHeight20ft / z0);
      EXPECT_NEAR(p.SpeedAt(h), expected, 1e-12) << h;
    }
    EXPECT_NEAR(p.SpeedAt(kHeight20ft), 7.0, 1e-12);
    // clamped at 3 ft below (where the law would turn negative under z0)
    EXPECT_EQ(p.SpeedAt(0.5), p.SpeedAt(3.0 * kFoot));
    EXPECT_EQ(p.SpeedAt(-2.0), p.SpeedAt(3.0 * kFoot));
    EXPECT_GT(p.SpeedAt(0.0), 0.0);
  }
}

TEST(MeanWind, PowerShearAndNone) {
  MeanWindConfig c;
  c.speed = 4.0;
  c.reference_height = 10.0;
  c.shear = ShearModel::kPower;
  const MeanWindProfile p(c);
  for (double h : {0.5, 2.0, 10.0, 50.0}) {
    EXPECT_NEAR(p.SpeedAt(h), 4.0 * std::pow(h / 10.0, 1.0 / 7.0), 1e-12) << h;
  }
  EXPECT_EQ(p.SpeedAt(0.0), 0.0);
  EXPECT_EQ(p.SpeedAt(-1.0), 0.0);
  c.shear = ShearModel::kNone;
  const MeanWindProfile flat(c);
  EXPECT_EQ(flat.SpeedAt(0.1), 4.0);
  EXPECT_EQ(flat.SpeedAt(80.0), 4.0);
}

TEST(MeanWind, DirectionIsTowardCounterClockwiseFromEast) {
  MeanWindConfig c;
  c.speed = 2.0;
  c.direction_deg = 90.0;  // blowing toward north
  MeanWind north(c);
  EXPECT_NEAR((north.VelocityAt(0.0, Eigen::Vector3d(5, 6, 2)) - Eigen::Vector3d(0, 2, 0)).norm(),
              0.0, 1e-15);
  c.direction_deg = 30.0;
  const MeanWindProfile p(c);
  EXPECT_NEAR((p.VelocityAt(1.0) - 2.0 * Eigen::Vector3d(std::sqrt(3.0) / 2, 0.5, 0)).norm(), 0.0,
              1e-15);
  EXPECT_NEAR(p.along_W().norm(), 1.0, 1e-15);
  EXPECT_NEAR((p.across_W() - Eigen::Vector3d::UnitZ().cross(p.along_W())).norm(), 0.0, 1e-15);
  // the field uses the point's height
  c.shear = ShearModel::kPower;
  MeanWind sheared(c);
  EXPECT_NEAR(sheared.VelocityAt(0.0, Eigen::Vector3d(0, 0, 1.0)).norm(),
              2.0 * std::pow(1.0 / kHeight20ft, 1.0 / 7.0), 1e-12);
}

}  // namespace
}  // namespace deltabench::wind
