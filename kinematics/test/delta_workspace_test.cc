// The arm's workspace within its joint limits: the reserve is the distance to the nearest
// bound as a fraction of the range, and the lateral reach at a height is the largest circle
// whose every point keeps the asked reserve.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "kinematics/delta_workspace.h"

namespace deltabench::kinematics {
namespace {

TEST(DeltaWorkspaceTest, ReserveIsTheDistanceToTheNearestBoundOverTheRange) {
  const DeltaGeometry g;  // [-0.6, 1.4]: range 2
  EXPECT_DOUBLE_EQ(JointReserve(g, Eigen::Vector3d(0.35, 0.35, 0.35)), 0.95 / 2.0);
  EXPECT_NEAR(JointReserve(g, Eigen::Vector3d(0.4, 1.3, 0.0)), 0.1 / 2.0, 1e-12);
  EXPECT_NEAR(JointReserve(g, Eigen::Vector3d(0.4, 1.5, 0.0)), -0.1 / 2.0, 1e-12);
  const Eigen::Vector3d r = JointReserves(g, Eigen::Vector3d(-0.5, 0.4, 1.2));
  EXPECT_NEAR(r(0), 0.05, 1e-12);
  EXPECT_NEAR(r(1), 0.5, 1e-12);
  EXPECT_NEAR(r(2), 0.1, 1e-12);
}

TEST(DeltaWorkspaceTest, ReserveAtAPointIsTheInverseKinematicsPose) {
  const DeltaGeometry g;
  const DeltaKinematics kin(g);
  const Eigen::Vector3d q(0.2, 0.5, 0.9);
  const Eigen::Vector3d p = kin.Forward(q);
  ASSERT_TRUE(ReserveAt(g, p).has_value());
  EXPECT_NEAR(*ReserveAt(g, p), JointReserve(g, q), 1e-9);
  EXPECT_FALSE(ReserveAt(g, Eigen::Vector3d(0.0, 0.0, -0.5)).has_value());  // beyond the arms
}

// The reach at a height: every point of the circle of that radius keeps the reserve, and a
// circle 1 mm wider has a point that does not.
TEST(DeltaWorkspaceTest, LateralReachIsTheWidestCircleThatKeepsTheReserve) {
  const DeltaGeometry g;
  for (const double z : {-0.09, -0.117, -0.15}) {
    for (const double reserve : {0.0, 0.15}) {
      const double rho = LateralReach(g, z, reserve);
      std::cout << "measured: z = " << z << " m, reserve " << reserve << ": reach " << rho
                << " m\n";
      ASSERT_GT(rho, 0.0);
      double worst_in = 1.0;
      double worst_out = 1.0;
      for (int k = 0; k < 720; ++k) {
        const double a = 2.0 * M_PI * k / 720.0;
        const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
        const auto in = ReserveAt(g, Eigen::Vector3d(0, 0, z) + (rho - 1e-5) * dir);
        const auto out = ReserveAt(g, Eigen::Vector3d(0, 0, z) + (rho + 1e-3) * dir);
        worst_in = std::min(worst_in, in ? *in : -1.0);
        worst_out = std::min(worst_out, out ? *out : -1.0);
      }
      EXPECT_GE(worst_in, reserve - 2e-3);  // between the scan's 144 azimuths
      EXPECT_LT(worst_out, reserve);
    }
  }
  // more reserve, less reach
  EXPECT_LT(LateralReach(g, -0.117, 0.15), LateralReach(g, -0.117, 0.0));
}

TEST(DeltaWorkspaceTest, TableSpansTheHeightsWhereTheAxisIsInsideTheBounds) {
  const DeltaGeometry g;
  WorkspaceScan scan;
  scan.z_step = 0.01;
  const std::vector<WorkspaceRow> rows = WorkspaceTable(g, scan);
  ASSERT_FALSE(rows.empty());
  for (const WorkspaceRow& r : rows) {
    ASSERT_TRUE(r.axis_reserve.has_value());
    EXPECT_GE(*r.axis_reserve, 0.0);
    EXPECT_LE(r.radius_reserve, r.radius);
  }
}

}  // namespace
}  // namespace deltabench::kinematics
