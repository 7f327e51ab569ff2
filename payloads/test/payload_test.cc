#include "payloads/payload.h"

#include <gtest/gtest.h>

namespace deltabench::payloads {
namespace {

TEST(PayloadTest, SphereInertiaIsTwoFifthsMR2) {
  PayloadSpec s;
  s.mass = 0.4;
  s.shape = Shape::kSphere;
  s.radius = 0.03;
  const Eigen::Vector3d i = PrincipalInertia(s);
  EXPECT_DOUBLE_EQ(i.x(), 0.4 * 0.4 * 0.03 * 0.03);
  EXPECT_DOUBLE_EQ(i.y(), i.x());
  EXPECT_DOUBLE_EQ(i.z(), i.x());
}

TEST(PayloadTest, BoxAndCylinderInertia) {
  PayloadSpec b;
  b.mass = 1.2;
  b.shape = Shape::kBox;
  b.box_size = {0.1, 0.2, 0.3};
  const Eigen::Vector3d ib = PrincipalInertia(b);
  EXPECT_DOUBLE_EQ(ib.x(), 1.2 * (0.04 + 0.09) / 12.0);
  EXPECT_DOUBLE_EQ(ib.y(), 1.2 * (0.01 + 0.09) / 12.0);
  EXPECT_DOUBLE_EQ(ib.z(), 1.2 * (0.01 + 0.04) / 12.0);

  PayloadSpec c;
  c.mass = 2.0;
  c.shape = Shape::kCylinder;
  c.radius = 0.05;
  c.height = 0.2;
  const Eigen::Vector3d ic = PrincipalInertia(c);
  EXPECT_DOUBLE_EQ(ic.z(), 0.5 * 2.0 * 0.0025);
  EXPECT_DOUBLE_EQ(ic.x(), 2.0 * (3 * 0.0025 + 0.04) / 12.0);
}

TEST(PayloadTest, ValidateRejectsUnphysicalSpecs) {
  PayloadSpec s;
  s.mass = -0.1;
  EXPECT_THROW(Validate(s), std::invalid_argument);
  s.mass = 0.2;
  s.shape = Shape::kGiven;
  s.inertia_diag = {1e-4, 1e-4, 5e-4};  // violates the triangle inequality
  EXPECT_THROW(Validate(s), std::invalid_argument);
  s.inertia_diag = {1e-4, 1e-4, 1.5e-4};
  EXPECT_NO_THROW(Validate(s));
}

TEST(PayloadTest, ShapeNamesRoundTrip) {
  for (Shape s : {Shape::kSphere, Shape::kBox, Shape::kCylinder, Shape::kGiven}) {
    EXPECT_EQ(ParseShape(ShapeName(s)), s);
  }
  EXPECT_THROW(ParseShape("cone"), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::payloads
