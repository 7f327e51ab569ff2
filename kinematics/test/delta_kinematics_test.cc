#include "kinematics/delta_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

#include "common/constants.h"
#include "common/random_stream.h"

namespace deltabench::kinematics {
namespace {

Eigen::Vector3d Radial(int i) {
  const double phi = DeltaKinematics::Azimuth(i);
  return {std::cos(phi), std::sin(phi), 0.0};
}

// |joint_i - elbow_i| - L_l for every arm
Eigen::Vector3d ClosureResidual(const DeltaKinematics& kin, const Eigen::Vector3d& q,
                                const Eigen::Vector3d& p) {
  Eigen::Vector3d res;
  for (int i = 0; i < 3; ++i) {
    res(i) = (kin.PlatformJoint(i, p) - kin.Elbow(i, q(i))).norm() - kin.geometry().lower_arm;
  }
  return res;
}

// cosine between the lower arm and the upper arm's direction of motion, computed here from
// the public geometry only: > 0 on the elbow-out branch
double ElbowOutCosine(const DeltaKinematics& kin, int i, double q_i, const Eigen::Vector3d& p) {
  const Eigen::Vector3d beta = (kin.PlatformJoint(i, p) - kin.Elbow(i, q_i)).normalized();
  const Eigen::Vector3d rate =
      -std::sin(q_i) * Radial(i) - std::cos(q_i) * Eigen::Vector3d::UnitZ();
  return beta.dot(rate);
}

Eigen::Vector3d UniformQ(RandomStream& rng, const DeltaGeometry& g, double margin = 0.0) {
  return {rng.Uniform(g.q_min + margin, g.q_max - margin),
          rng.Uniform(g.q_min + margin, g.q_max - margin),
          rng.Uniform(g.q_min + margin, g.q_max - margin)};
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

TEST(DeltaKinematicsTest, Conventions) {
  const DeltaKinematics kin{DeltaGeometry{}};
  const DeltaGeometry& g = kin.geometry();
  EXPECT_DOUBLE_EQ(DeltaKinematics::Azimuth(0), 0.0);
  EXPECT_DOUBLE_EQ(DeltaKinematics::Azimuth(1), 2.0 * kPi / 3.0);
  EXPECT_DOUBLE_EQ(DeltaKinematics::Azimuth(2), 4.0 * kPi / 3.0);
  // arm 0 lies along +x
  EXPECT_LT((kin.Shoulder(0) - Eigen::Vector3d(g.base_radius, 0, 0)).norm(), 1e-15);
  EXPECT_LT((kin.Elbow(0, 0.0) - Eigen::Vector3d(g.base_radius + g.upper_arm, 0, 0)).norm(), 1e-15);
  for (int i = 0; i < 3; ++i) {
    // q = 0: elbow horizontal, outward, at radius R + L_u
    const Eigen::Vector3d e0 = kin.Elbow(i, 0.0);
    EXPECT_NEAR(e0.z(), 0.0, 1e-15);
    EXPECT_NEAR(e0.head<2>().norm(), g.base_radius + g.upper_arm, 1e-15);
    EXPECT_NEAR(e0.dot(Radial(i)), g.base_radius + g.upper_arm, 1e-15);
    // q > 0 moves the elbow down, q < 0 up
    EXPECT_NEAR(kin.Elbow(i, 0.3).z(), -g.upper_arm * std::sin(0.3), 1e-15);
    EXPECT_GT(kin.Elbow(i, -0.3).z(), 0.0);
    EXPECT_LT((kin.PlatformJoint(i, Eigen::Vector3d(0.01, 0.02, -0.1)) -
               Eigen::Vector3d(0.01, 0.02, -0.1) - g.effector_radius * Radial(i))
                  .norm(),
              1e-15);
  }
  // the default pose: platform on the z axis below A, at the analytic height
  const double q0 = 0.35;
  const Eigen::Vector3d p = kin.Forward(Eigen::Vector3d::Constant(q0));
  const double horizontal = g.base_radius - g.effector_radius + g.upper_arm * std::cos(q0);
  const double z =
      -g.upper_arm * std::sin(q0) - std::sqrt(g.lower_arm * g.lower_arm - horizontal * horizontal);
  EXPECT_NEAR(p.x(), 0.0, 1e-15);
  EXPECT_NEAR(p.y(), 0.0, 1e-15);
  EXPECT_NEAR(p.z(), z, 1e-15);
  EXPECT_NEAR(p.z(), -0.1170, 1e-4);
  EXPECT_THROW((void)DeltaKinematics::Azimuth(3), std::out_of_range);
}

TEST(DeltaKinematicsTest, JointMargin) {
  const DeltaKinematics kin{DeltaGeometry{}};
  EXPECT_NEAR(kin.JointMargin(Eigen::Vector3d::Constant(0.35)), 0.95, 1e-15);
  EXPECT_NEAR(kin.JointMargin(Eigen::Vector3d(0.35, 1.3, -0.55)), 0.05, 1e-15);
  EXPECT_NEAR(kin.JointMargin(Eigen::Vector3d(0.35, 1.5, 0.0)), -0.1, 1e-15);
}

// random q: FK closes the loop, IK(FK(q)) = q on the elbow-out branch
TEST(DeltaKinematicsTest, RandomRoundTripFromJoints) {
  const DeltaKinematics kin{DeltaGeometry{}};
  RandomStream rng(20240601, 11);
  int closed = 0;
  int elbow_out = 0;
  double worst_q = 0.0;
  double worst_closure = 0.0;
  const int n = 5000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d q = UniformQ(rng, kin.geometry());
    const auto p = kin.TryForward(q);
    if (!p) continue;
    ++closed;
    worst_closure = std::max(worst_closure, ClosureResidual(kin, q, *p).cwiseAbs().maxCoeff());
    bool out = true;
    for (int i = 0; i < 3; ++i) out = out && ElbowOutCosine(kin, i, q(i), *p) > 1e-6;
    if (!out) continue;
    ++elbow_out;
    const auto q_back = kin.TryInverse(*p);
    ASSERT_TRUE(q_back.has_value()) << "q = " << q.transpose();
    worst_q = std::max(worst_q, (*q_back - q).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_closure, 1e-12);
  EXPECT_LT(worst_q, 1e-9);
  // the test is not vacuous: most random joint vectors close and are elbow-out
  EXPECT_GT(closed, n * 8 / 10);
  EXPECT_GT(elbow_out, n / 2);
  std::printf("closed %d / %d, elbow-out %d, worst |dq| %.3e rad, worst closure %.3e m\n", closed,
              n, elbow_out, worst_q, worst_closure);
}

// random points in a box around the default pose: IK closes the loop, FK(IK(p)) = p
TEST(DeltaKinematicsTest, RandomRoundTripFromPositions) {
  const DeltaKinematics kin{DeltaGeometry{}};
  RandomStream rng(20240601, 12);
  const Eigen::Vector3d centre = kin.Forward(Eigen::Vector3d::Constant(0.35));
  int inside = 0;
  double worst_p = 0.0;
  double worst_closure = 0.0;
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d p =
        centre + Eigen::Vector3d(rng.Uniform(-0.08, 0.08), rng.Uniform(-0.08, 0.08),
                                 rng.Uniform(-0.08, 0.08));
    if (!kin.InWorkspace(p)) continue;
    ++inside;
    const Eigen::Vector3d q = kin.Inverse(p);
    worst_closure = std::max(worst_closure, ClosureResidual(kin, q, p).cwiseAbs().maxCoeff());
    for (int i = 0; i < 3; ++i) EXPECT_GT(ElbowOutCosine(kin, i, q(i), p), 0.0);
    worst_p = std::max(worst_p, (kin.Forward(q) - p).norm());
  }
  EXPECT_GT(inside, n / 5);
  EXPECT_LT(worst_closure, 1e-12);
  EXPECT_LT(worst_p, 1e-12);
}

TEST(DeltaKinematicsTest, JacobianMatchesFiniteDifferences) {
  const DeltaKinematics kin{DeltaGeometry{}};
  RandomStream rng(20240601, 13);
  const double h = 1e-6;
  int checked = 0;
  double worst = 0.0;
  for (int k = 0; k < 2000 && checked < 500; ++k) {
    const Eigen::Vector3d q = UniformQ(rng, kin.geometry(), 2 * h);
    const auto J = kin.TryJacobian(q);
    if (!J) continue;
    Eigen::Matrix3d fd;
    bool ok = true;
    for (int c = 0; c < 3 && ok; ++c) {
      const auto p_plus = kin.TryForward(q + h * Eigen::Vector3d::Unit(c));
      const auto p_minus = kin.TryForward(q - h * Eigen::Vector3d::Unit(c));
      ok = p_plus && p_minus;
      if (ok) fd.col(c) = (*p_plus - *p_minus) / (2 * h);
    }
    if (!ok) continue;
    ++checked;
    worst = std::max(worst, (fd - *J).norm() / J->norm());
  }
  EXPECT_GT(checked, 400);
  EXPECT_LT(worst, 1e-6);
  std::printf("Jacobian vs central differences: %d configurations, worst relative %.3e\n", checked,
              worst);
}

TEST(DeltaKinematicsTest, VelocityMapsAreInverse) {
  const DeltaKinematics kin{DeltaGeometry{}};
  RandomStream rng(20240601, 14);
  int checked = 0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d q = UniformQ(rng, kin.geometry());
    const auto J = kin.TryJacobian(q);
    if (!J) continue;
    ++checked;
    const Eigen::Vector3d q_dot(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Vector3d v = kin.PlatformVelocity(q, q_dot);
    EXPECT_LT((v - *J * q_dot).norm(), 1e-12 * (1.0 + v.norm()));
    const Eigen::Vector3d q_dot_back = kin.JointVelocity(q, v);
    EXPECT_LT((q_dot_back - q_dot).norm(), 1e-9 * q_dot.norm());
    const auto q_dot_try = kin.TryJointVelocity(q, v);
    ASSERT_TRUE(q_dot_try.has_value());
    EXPECT_LT((*q_dot_try - q_dot).norm(), 1e-9 * q_dot.norm());
    const Eigen::Vector3d v2(0.1 * rng.Normal(), 0.1 * rng.Normal(), 0.1 * rng.Normal());
    EXPECT_LT((kin.PlatformVelocity(q, kin.JointVelocity(q, v2)) - v2).norm(), 1e-9 * v2.norm());
  }
  EXPECT_GT(checked, 700);
}

// all three arms fully stretched (upper arm collinear with lower arm), platform on the axis
TEST(DeltaKinematicsTest, StretchedArmsAreSingular) {
  DeltaGeometry g;
  g.q_max = 2.0;  // let the stretched pose lie inside the joint bounds
  const DeltaKinematics kin(g);
  const double reach = g.upper_arm + g.lower_arm;
  const double rho = g.effector_radius - g.base_radius;
  const double z = -std::sqrt(reach * reach - rho * rho);
  const double q_s = std::atan2(-z, rho);
  const Eigen::Vector3d q = Eigen::Vector3d::Constant(q_s);
  const Eigen::Vector3d p = kin.Forward(q);
  EXPECT_LT((p - Eigen::Vector3d(0, 0, z)).norm(), 1e-7);
  EXPECT_FALSE(kin.TryJacobian(q).has_value());
  EXPECT_FALSE(kin.TryJointVelocity(q, Eigen::Vector3d(0, 0, 0.1)).has_value());
  const std::string why = ErrorOf([&] { (void)kin.Jacobian(q); });
  EXPECT_TRUE(Contains(why, "arm 0") && Contains(why, "arm 1") && Contains(why, "arm 2")) << why;
  EXPECT_TRUE(Contains(why, "collinear")) << why;
  EXPECT_THROW((void)kin.JointVelocity(q, Eigen::Vector3d(0, 0, 0.1)), KinematicsError);
  // the stretched point is reachable but not in the workspace
  EXPECT_TRUE(kin.TryInverse(Eigen::Vector3d(0, 0, z)).has_value());
  EXPECT_FALSE(kin.InWorkspace(Eigen::Vector3d(0, 0, z)));
  EXPECT_TRUE(Contains(kin.WorkspaceViolation(Eigen::Vector3d(0, 0, z)), "singular"));
  // a little less stretched: regular again
  const Eigen::Vector3d q_in = Eigen::Vector3d::Constant(q_s - 0.05);
  EXPECT_TRUE(kin.TryJacobian(q_in).has_value());
}

// one arm stretched while the others are not: only that arm is named
TEST(DeltaKinematicsTest, OneStretchedArmIsNamed) {
  DeltaGeometry g;
  g.q_min = -kPi;  // no joint bounds: the workspace ends where an arm stretches
  g.q_max = kPi;
  g.singularity_tolerance = 0.02;
  const DeltaKinematics kin(g);
  const Eigen::Vector3d centre = kin.Forward(Eigen::Vector3d::Constant(0.35));
  // outward between arms 0 and 1, a little downward: arm 1 stretches first
  const double az = kPi / 6.0;
  const double el = -kPi / 8.0;
  const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  double lo = 0.0;
  double hi = 0.3;
  ASSERT_TRUE(kin.InWorkspace(centre));
  ASSERT_FALSE(kin.InWorkspace(centre + hi * d));
  while (hi - lo > 1e-10) {
    const double mid = 0.5 * (lo + hi);
    (kin.InWorkspace(centre + mid * d) ? lo : hi) = mid;
  }
  // just outside: reachable but singular for arm 1 only
  const Eigen::Vector3d p = centre + hi * d;
  const std::string violation = kin.WorkspaceViolation(p);
  EXPECT_TRUE(Contains(violation, "arm 1") && Contains(violation, "singular")) << violation;
  const auto q = kin.TryInverse(p);
  ASSERT_TRUE(q.has_value());
  const std::string why = ErrorOf([&] { (void)kin.Jacobian(*q); });
  EXPECT_TRUE(Contains(why, "arm 1") && Contains(why, "collinear")) << why;
  EXPECT_FALSE(Contains(why, "arm 0")) << why;
  EXPECT_FALSE(Contains(why, "arm 2")) << why;
  EXPECT_FALSE(Contains(why, "det M")) << why;
  EXPECT_NEAR(std::abs(ElbowOutCosine(kin, 1, (*q)(1), p)), g.singularity_tolerance, 1e-6);
  // just inside: regular
  EXPECT_TRUE(kin.TryJacobian(kin.Inverse(centre + lo * d)).has_value());
  // farther out arm 1 cannot reach at all
  const std::string beyond = kin.WorkspaceViolation(centre + (hi + 0.02) * d);
  EXPECT_TRUE(Contains(beyond, "arm 1: p_AE is out of reach by")) << beyond;
}

// lower arms all horizontal: rows of M coplanar, det M = 0
TEST(DeltaKinematicsTest, CoplanarLowerArmsAreSingular) {
  DeltaGeometry g;
  g.lower_arm = 0.12;
  const DeltaKinematics kin(g);
  const double q_c = std::acos((g.lower_arm - (g.base_radius - g.effector_radius)) / g.upper_arm);
  const Eigen::Vector3d q = Eigen::Vector3d::Constant(q_c);
  const Eigen::Vector3d p = kin.Forward(q);
  EXPECT_NEAR(p.z(), kin.Elbow(0, q_c).z(), 1e-6);
  EXPECT_FALSE(kin.TryJacobian(q).has_value());
  const std::string why = ErrorOf([&] { (void)kin.Jacobian(q); });
  EXPECT_TRUE(Contains(why, "det M")) << why;
  EXPECT_THROW((void)kin.PlatformVelocity(q, Eigen::Vector3d(1, 0, 0)), KinematicsError);
  // the joint-rate map only inverts V, which is regular here
  const Eigen::Vector3d q_dot = kin.JointVelocity(q, Eigen::Vector3d(0, 0, 0.1));
  EXPECT_TRUE(q_dot.allFinite());
  // near it, M is ill-conditioned but the tolerance still accepts it: no huge numbers
  const Eigen::Vector3d q_near = Eigen::Vector3d::Constant(q_c + 0.05);
  const auto J = kin.TryJacobian(q_near);
  ASSERT_TRUE(J.has_value());
  EXPECT_TRUE(J->allFinite());
}

TEST(DeltaKinematicsTest, OutOfWorkspaceNamesTheArm) {
  const DeltaKinematics kin{DeltaGeometry{}};
  // far along +x: arms 1 and 2 cannot reach
  const Eigen::Vector3d far(0.3, 0.0, -0.1);
  EXPECT_FALSE(kin.InWorkspace(far));
  EXPECT_FALSE(kin.TryInverse(far).has_value());
  std::string why = ErrorOf([&] { (void)kin.Inverse(far); });
  EXPECT_TRUE(Contains(why, "arm 1") && Contains(why, "out of reach by")) << why;
  EXPECT_TRUE(Contains(why, "arm 2")) << why;
  EXPECT_EQ(kin.WorkspaceViolation(far).empty(), false);
  // too close to the base
  why = ErrorOf([&] { (void)kin.Inverse(Eigen::Vector3d::Zero()); });
  EXPECT_TRUE(Contains(why, "arm 0") && Contains(why, "too close")) << why;
  // reachable on the axis but beyond q_max
  const Eigen::Vector3d low(0.0, 0.0, -0.25);
  why = ErrorOf([&] { (void)kin.Inverse(low); });
  EXPECT_TRUE(Contains(why, "arm 0") && Contains(why, "above arm.q_max")) << why;
  EXPECT_TRUE(Contains(kin.WorkspaceViolation(low), "above arm.q_max"));
  EXPECT_THROW((void)kin.Inverse(Eigen::Vector3d(std::nan(""), 0, -0.1)), KinematicsError);
  EXPECT_TRUE(kin.WorkspaceViolation(Eigen::Vector3d(0.0, 0.0, -0.12)).empty());
  // forward: q outside the bounds names the arm and the amount
  why = ErrorOf([&] { (void)kin.Forward(Eigen::Vector3d(0.35, 1.5, 0.35)); });
  EXPECT_TRUE(Contains(why, "arm 1") && Contains(why, "0.1 rad above arm.q_max")) << why;
  EXPECT_FALSE(kin.TryForward(Eigen::Vector3d(0.35, 0.35, -0.7)).has_value());
  // forward: lower arms too short to close
  DeltaGeometry g;
  g.lower_arm = 0.12;
  const DeltaKinematics short_arms(g);
  why = ErrorOf([&] { (void)short_arms.Forward(Eigen::Vector3d::Zero()); });
  EXPECT_TRUE(Contains(why, "do not meet")) << why;
  EXPECT_FALSE(short_arms.TryForward(Eigen::Vector3d::Zero()).has_value());
  EXPECT_FALSE(short_arms.TryJacobian(Eigen::Vector3d::Zero()).has_value());
}

TEST(DeltaKinematicsTest, GeometryValidation) {
  auto message = [](const std::function<void(DeltaGeometry&)>& edit) {
    DeltaGeometry g;
    edit(g);
    try {
      const DeltaKinematics kin(g);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_TRUE(message([](DeltaGeometry&) {}).empty());
  EXPECT_TRUE(Contains(message([](DeltaGeometry& g) { g.base_radius = 0; }), "base_radius"));
  EXPECT_TRUE(
      Contains(message([](DeltaGeometry& g) { g.effector_radius = -0.01; }), "effector_radius"));
  EXPECT_TRUE(Contains(message([](DeltaGeometry& g) { g.upper_arm = -0.1; }), "upper_arm"));
  EXPECT_TRUE(Contains(message([](DeltaGeometry& g) { g.lower_arm = std::nan(""); }), "lower_arm"));
  EXPECT_TRUE(
      Contains(message([](DeltaGeometry& g) { g.effector_radius = 0.5; }), "effector_radius"));
  EXPECT_TRUE(Contains(message([](DeltaGeometry& g) { g.q_min = 1.5; }), "q_min"));
  EXPECT_TRUE(Contains(message([](DeltaGeometry& g) { g.q_max = 4.0; }), "q_max"));
  EXPECT_TRUE(Contains(message([](DeltaGeometry& g) { g.singularity_tolerance = 0; }),
                       "singularity_tolerance"));
  // lower arm shorter than any horizontal elbow-to-joint gap: no arm can close
  EXPECT_TRUE(Contains(message([](DeltaGeometry& g) { g.lower_arm = 0.05; }), "no arm can close"));
}

// the reference experiment moves the end-effector by a few cm around the default pose
TEST(DeltaKinematicsTest, WorkspaceContainsSphereAroundDefaultPose) {
  const DeltaKinematics kin{DeltaGeometry{}};
  const Eigen::Vector3d centre = kin.Forward(Eigen::Vector3d::Constant(0.35));
  const double radius = 0.03;
  RandomStream rng(20240601, 15);
  int failures = 0;
  double min_margin = 1e9;
  for (int k = 0; k < 4000; ++k) {
    // half on the sphere's surface, half inside
    Eigen::Vector3d d(rng.Normal(), rng.Normal(), rng.Normal());
    d.normalize();
    const double s = (k % 2 == 0) ? 1.0 : std::cbrt(rng.Uniform());
    const Eigen::Vector3d p = centre + radius * s * d;
    const std::string why = kin.WorkspaceViolation(p);
    if (!why.empty()) {
      ++failures;
      ADD_FAILURE() << "p = " << p.transpose() << ": " << why;
      if (failures > 5) break;
      continue;
    }
    min_margin = std::min(min_margin, kin.JointMargin(kin.Inverse(p)));
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(min_margin, 0.0);
  std::printf("3 cm sphere around p = (%.4f, %.4f, %.4f): smallest joint margin %.3f rad\n",
              centre.x(), centre.y(), centre.z(), min_margin);
}

}  // namespace
}  // namespace deltabench::kinematics
