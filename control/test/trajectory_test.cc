#include "control/trajectory.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common/constants.h"
#include "common/random_stream.h"
#include "kinematics/delta_kinematics.h"

namespace deltabench::control {
namespace {

struct Peaks {
  double v{0}, a{0}, j{0};
};

// peak |v|, |a|, |j| over a dense uniform grid of [0, t_end]
Peaks PeakMagnitudes(const Trajectory& traj, double t_end, int n = 20000) {
  Peaks peaks;
  for (int k = 0; k <= n; ++k) {
    const TrajectorySample s = traj.Sample(t_end * k / n);
    peaks.v = std::max(peaks.v, s.v.norm());
    peaks.a = std::max(peaks.a, s.a.norm());
    peaks.j = std::max(peaks.j, s.j.norm());
  }
  return peaks;
}

struct FdErrors {
  double v{0}, a{0}, j{0};  // worst error relative to the peak magnitude
};

// central differences of p, v, a at random times in [h, t_end] against v, a, j
FdErrors FiniteDifferenceErrors(const Trajectory& traj, double t_end, double h,
                                std::uint64_t stream, int n = 2000) {
  const Peaks peaks = PeakMagnitudes(traj, t_end);
  RandomStream rng(7, stream);
  FdErrors worst;
  for (int k = 0; k < n; ++k) {
    const double t = rng.Uniform(h, t_end);
    const TrajectorySample s = traj.Sample(t);
    const TrajectorySample plus = traj.Sample(t + h);
    const TrajectorySample minus = traj.Sample(t - h);
    worst.v = std::max(worst.v, ((plus.p - minus.p) / (2 * h) - s.v).norm() / peaks.v);
    worst.a = std::max(worst.a, ((plus.v - minus.v) / (2 * h) - s.a).norm() / peaks.a);
    worst.j = std::max(worst.j, ((plus.a - minus.a) / (2 * h) - s.j).norm() / peaks.j);
  }
  return worst;
}

void ExpectConsistentDerivatives(const Trajectory& traj, double t_end, double h,
                                 std::uint64_t stream, const char* what) {
  const FdErrors e = FiniteDifferenceErrors(traj, t_end, h, stream);
  EXPECT_LT(e.v, 1e-6) << what;
  EXPECT_LT(e.a, 1e-6) << what;
  EXPECT_LT(e.j, 1e-6) << what;
  std::printf("%-28s finite differences, worst relative error: v %.2e  a %.2e  j %.2e\n", what, e.v,
              e.a, e.j);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

// the default end-effector pose, frame A
Eigen::Vector3d DefaultEffector() {
  return kinematics::DeltaKinematics(kinematics::DeltaGeometry{})
      .Forward(Eigen::Vector3d::Constant(0.35));
}

TEST(TrajectoryTest, HoldIsConstant) {
  const Hold hold(Eigen::Vector3d(1, -2, 3), 0.4);
  EXPECT_EQ(hold.duration(), 0.0);
  for (const double t : {-1.0, 0.0, 0.5, 1e6}) {
    const TrajectorySample s = hold.Sample(t);
    EXPECT_EQ(s.p, Eigen::Vector3d(1, -2, 3));
    EXPECT_EQ(s.v, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.a, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.j, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.yaw, 0.4);
    EXPECT_EQ(s.yaw_rate, 0.0);
  }
}

TEST(TrajectoryTest, WaypointDerivativesAreConsistent) {
  const Eigen::Vector3d c = DefaultEffector();
  const std::vector<Eigen::Vector3d> box = {c, c + Eigen::Vector3d(0.03, 0, 0),
                                            c + Eigen::Vector3d(0.03, 0.03, -0.02),
                                            c + Eigen::Vector3d(-0.02, 0.01, 0.02), c};
  const PointToPoint fast(box, 0.10, 2.9);
  ExpectConsistentDerivatives(fast, fast.duration() + 0.1, 1e-7, 1, "waypoints 0.10 m/s");
  const PointToPoint slow(box, 0.05, 2.9, 50.0, 0.2);
  ExpectConsistentDerivatives(slow, slow.duration() + 0.1, 1e-7, 2, "waypoints jerk, dwell");
  // long base-scale segments
  const PointToPoint base({Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(3, 1, 1.5),
                           Eigen::Vector3d(3, 1, 1.5), Eigen::Vector3d(-1, 2, 1)},
                          1.5, 2.0, 5.0);
  ExpectConsistentDerivatives(base, base.duration() + 0.5, 1e-6, 3, "waypoints base");
  const PointToPoint cyclic(box, 0.10, 2.9, std::numeric_limits<double>::infinity(), 0.1, true);
  ExpectConsistentDerivatives(cyclic, 10.0, 1e-7, 4, "waypoints cyclic");
}

TEST(TrajectoryTest, WaypointLimitsAreRespected) {
  const Eigen::Vector3d c = DefaultEffector();
  struct Case {
    double v_max, a_max, j_max, length;
  };
  const double inf = std::numeric_limits<double>::infinity();
  // long, short (no cruise), jerk-limited long, jerk-limited short
  for (const Case& k :
       {Case{0.10, 2.9, inf, 0.05}, Case{0.10, 2.9, inf, 0.002}, Case{1.5, 2.0, 4.0, 4.0},
        Case{1.5, 2.0, 4.0, 0.3}, Case{0.05, 2.9, inf, 0.03}}) {
    const Eigen::Vector3d dir = Eigen::Vector3d(1, -2, 0.5).normalized();
    const PointToPoint traj({c, c + k.length * dir}, k.v_max, k.a_max, k.j_max);
    const Peaks peaks = PeakMagnitudes(traj, traj.duration(), 200000);
    EXPECT_LE(peaks.v, k.v_max * (1 + 1e-9));
    EXPECT_LE(peaks.a, k.a_max * (1 + 1e-12));  // |a| of a unit direction: ulp level
    if (std::isfinite(k.j_max)) {
      EXPECT_LE(peaks.j, k.j_max * (1 + 1e-9));
    }
    // at least one limit is active: the profile is as fast as its shape allows
    const double tight = std::max(
        {peaks.v / k.v_max, peaks.a / k.a_max, std::isfinite(k.j_max) ? peaks.j / k.j_max : 0.0});
    EXPECT_GT(tight, 0.999);
    // Durations against closed forms. The time-optimal profile under |v| <= v_max and
    // |a| <= a_max is the trapezoid: T* = D / v_p + v_p / a_max, v_p = min(v_max,
    // sqrt(a_max D)); no profile within the limits is faster. The sin^2 acceleration of peak
    // A has mean A / 2 over each ramp, so without a jerk limit this family's fastest profile
    // is the trapezoid of acceleration a_max / 2: T = D / v_s + 2 v_s / a_max, v_s =
    // min(v_max, sqrt(a_max D / 2)) (1 to 2 times T*; sqrt 2 times when it does not cruise).
    // A jerk limit can only lengthen it.
    const double vp = std::min(k.v_max, std::sqrt(k.a_max * k.length));
    const double trapezoid = k.length / vp + vp / k.a_max;
    const double vs = std::min(k.v_max, std::sqrt(0.5 * k.a_max * k.length));
    const double sin2_trapezoid = k.length / vs + 2.0 * vs / k.a_max;
    std::printf(
        "D %.3f m: peak v %.4f (max %.2f), a %.4f (max %.2f), j %.1f; T %.6f s, "
        "sin^2 trapezoid %.6f s, time-optimal trapezoid %.6f s\n",
        k.length, peaks.v, k.v_max, peaks.a, k.a_max, peaks.j, traj.duration(), sin2_trapezoid,
        trapezoid);
    EXPECT_GE(traj.duration(), trapezoid * (1.0 - 1e-12));
    if (std::isfinite(k.j_max)) {
      EXPECT_GT(traj.duration(), sin2_trapezoid * (1.0 - 1e-12));
    } else {
      EXPECT_NEAR(traj.duration(), sin2_trapezoid, 1e-12 * sin2_trapezoid);
    }
  }
}

TEST(TrajectoryTest, WaypointsAreReachedExactlyAndHeld) {
  const std::vector<Eigen::Vector3d> w = {
      Eigen::Vector3d(0.01, 0.02, -0.1), Eigen::Vector3d(0.04, -0.01, -0.12),
      Eigen::Vector3d(0.04, -0.01, -0.12), Eigen::Vector3d(-0.02, 0.0, -0.09)};
  const double dwell = 0.25;
  const PointToPoint traj(w, 0.05, 2.9, std::numeric_limits<double>::infinity(), dwell, false, 0.3);
  EXPECT_EQ(traj.Sample(-1.0).p, w[0]);
  EXPECT_EQ(traj.Sample(0.0).p, w[0]);
  EXPECT_EQ(traj.Sample(0.0).v, Eigen::Vector3d::Zero());
  for (std::size_t k = 1; k < w.size(); ++k) {
    const double t = traj.ArrivalTime(k);
    for (const double dt : {0.0, 0.5 * dwell, dwell * 0.999}) {
      const TrajectorySample s = traj.Sample(t + dt);
      EXPECT_EQ(s.p, w[k]) << "waypoint " << k;
      EXPECT_EQ(s.v, Eigen::Vector3d::Zero());
      EXPECT_EQ(s.a, Eigen::Vector3d::Zero());
      EXPECT_EQ(s.j, Eigen::Vector3d::Zero());
      EXPECT_EQ(s.yaw, 0.3);
    }
    // continuous arrival
    EXPECT_LT((traj.Sample(t - 1e-9).p - w[k]).norm(), 1e-12);
    // straight line between waypoints
    const Eigen::Vector3d mid = traj.Sample(0.5 * (traj.ArrivalTime(k - 1) + dwell + t)).p;
    const Eigen::Vector3d seg = w[k] - w[k - 1];
    if (seg.norm() > 0) {
      EXPECT_LT((mid - w[k - 1]).cross(seg.normalized()).norm(), 1e-12);
    } else {
      EXPECT_EQ(mid, w[k]);
    }
  }
  EXPECT_DOUBLE_EQ(traj.duration(), traj.ArrivalTime(w.size() - 1) + dwell);
  EXPECT_EQ(traj.Sample(traj.duration()).p, w.back());
  EXPECT_EQ(traj.Sample(1e4).p, w.back());
  EXPECT_EQ(traj.Sample(1e4).v, Eigen::Vector3d::Zero());
  // a single waypoint holds it
  const PointToPoint one({w[1]}, 0.1, 1.0);
  EXPECT_EQ(one.duration(), 0.0);
  EXPECT_EQ(one.Sample(3.0).p, w[1]);
}

TEST(TrajectoryTest, CyclicWaypointsRepeat) {
  const std::vector<Eigen::Vector3d> w = {Eigen::Vector3d(0, 0, -0.117),
                                          Eigen::Vector3d(0.03, 0, -0.117),
                                          Eigen::Vector3d(0, 0.03, -0.117)};
  const PointToPoint traj(w, 0.1, 2.9, std::numeric_limits<double>::infinity(), 0.05, true);
  EXPECT_TRUE(std::isinf(traj.duration()));
  const double pass = traj.ArrivalTime(3) + 0.05;  // back at waypoint 0, after its dwell
  EXPECT_EQ(traj.Sample(traj.ArrivalTime(3)).p, w[0]);
  RandomStream rng(7, 20);
  for (int k = 0; k < 100; ++k) {
    const double t = rng.Uniform(0.0, pass);
    EXPECT_LT((traj.Sample(t + 3 * pass).p - traj.Sample(t).p).norm(), 1e-12);
  }
}

// experiment 1 (model.md §7): the end-effector moves at 5 or 10 cm/s with a peak
// acceleration of about 0.3 g, within the arm's workspace
TEST(TrajectoryTest, ExperimentOneEffectorMotionFitsTheArm) {
  const kinematics::DeltaKinematics kin{kinematics::DeltaGeometry{}};
  const Eigen::Vector3d c = DefaultEffector();
  TrajectoryConfig config;
  config.type = "waypoints";
  config.waypoints = {c,
                      c + Eigen::Vector3d(0.03, 0.0, 0.0),
                      c + Eigen::Vector3d(-0.015, 0.026, 0.0),
                      c + Eigen::Vector3d(-0.015, -0.026, 0.0),
                      c + Eigen::Vector3d(0.0, 0.0, -0.02),
                      c + Eigen::Vector3d(0.0, 0.0, 0.02)};
  config.a_max = 2.9;
  config.cyclic = true;
  for (const double v_max : {0.05, 0.10}) {
    config.v_max = v_max;
    const auto traj = MakeTrajectory(config, "effector_trajectory");
    const Peaks peaks = PeakMagnitudes(*traj, 20.0, 400000);
    EXPECT_NEAR(peaks.v, v_max, 1e-6 * v_max);
    EXPECT_NEAR(peaks.a, 2.9, 1e-3);
    EXPECT_NEAR(peaks.a / 9.81, 0.296, 1e-3);
    int outside = 0;
    for (int k = 0; k <= 4000; ++k) {
      outside += kin.InWorkspace(traj->Sample(20.0 * k / 4000).p) ? 0 : 1;
    }
    EXPECT_EQ(outside, 0);
    std::printf(
        "experiment 1 at %.2f m/s: peak speed %.5f m/s, peak acceleration %.4f m/s^2 "
        "(%.3f g)\n",
        v_max, peaks.v, peaks.a, peaks.a / 9.81);
  }
}

TEST(TrajectoryTest, CircleIsExactAfterRampIn) {
  const Eigen::Vector3d centre(0.5, -0.2, 1.0);
  const double radius = 0.06;
  const double speed = 0.05;
  const double ramp = 2.0;
  for (const Eigen::Vector3d& normal :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, -0.2, 1.0), Eigen::Vector3d(1, 0, 0)}) {
    const Circle circle(centre, radius, speed, normal, 0.7, ramp);
    EXPECT_DOUBLE_EQ(circle.period(), 2 * kPi * radius / speed);
    const Eigen::Vector3d n = normal.normalized();
    // starts from rest at the start phase
    const TrajectorySample s0 = circle.Sample(0.0);
    EXPECT_EQ(s0.v.norm(), 0.0);
    EXPECT_EQ(s0.a.norm(), 0.0);
    EXPECT_NEAR((s0.p - centre).norm(), radius, 1e-15);
    double last_speed = 0.0;
    RandomStream rng(7, 30);
    for (int k = 0; k <= 400; ++k) {
      // the ramp: speed rises monotonically to the final speed, never above it
      const double t = ramp * k / 400;
      const TrajectorySample s = circle.Sample(t);
      EXPECT_NEAR((s.p - centre).norm(), radius, 1e-14);
      EXPECT_NEAR((s.p - centre).dot(n), 0.0, 1e-14);
      EXPECT_GE(s.v.norm(), last_speed - 1e-15);
      EXPECT_LE(s.v.norm(), speed * (1 + 1e-12));
      last_speed = s.v.norm();
    }
    for (int k = 0; k < 200; ++k) {
      const double t = ramp + rng.Uniform(0.0, 50.0);
      const TrajectorySample s = circle.Sample(t);
      EXPECT_NEAR((s.p - centre).norm(), radius, 1e-14);
      EXPECT_NEAR(s.v.norm(), speed, 1e-14);
      EXPECT_NEAR(s.a.norm(), speed * speed / radius, 1e-13);
      EXPECT_NEAR(s.v.dot(n), 0.0, 1e-15);
      EXPECT_LT((circle.Sample(t + circle.period()).p - s.p).norm(), 1e-12);
    }
    ExpectConsistentDerivatives(circle, 3 * ramp, 1e-6, 31, "circle");
  }
  // counter-clockwise about +z, phase 0 on +x
  const Circle flat(Eigen::Vector3d::Zero(), 1.0, 1.0);
  EXPECT_LT((flat.Sample(0.0).p - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((flat.Sample(kPi / 2).p - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
}

TEST(TrajectoryTest, FigureEightRespectsTheSpeedLimit) {
  const Eigen::Vector3d centre(0, 0, 1.5);
  const double v_max = 1.5;  // experiment 2 (model.md §7)
  for (const double b : {0.0, 1.0}) {
    const FigureEight eight(centre, 2.0, v_max, b, Eigen::Vector3d::UnitZ(), 0.0, 3.0);
    const double half_y = 0.5 * (b > 0 ? b : 2.0);
    const Peaks peaks = PeakMagnitudes(eight, 3.0 + 2 * eight.period(), 200000);
    EXPECT_LE(peaks.v, v_max * (1 + 1e-12));
    EXPECT_GT(peaks.v, v_max * (1 - 1e-6));  // reached at the crossing
    const TrajectorySample s0 = eight.Sample(0.0);
    EXPECT_LT((s0.p - centre).norm(), 1e-15);
    EXPECT_EQ(s0.v.norm(), 0.0);
    RandomStream rng(7, 40);
    for (int k = 0; k < 200; ++k) {
      const double t = 3.0 + rng.Uniform(0.0, 100.0);
      const TrajectorySample s = eight.Sample(t);
      EXPECT_LE(std::abs(s.p.x() - centre.x()), 2.0 + 1e-12);
      EXPECT_LE(std::abs(s.p.y() - centre.y()), half_y + 1e-12);
      EXPECT_EQ(s.p.z(), centre.z());
      // Gerono: y / B = sin(theta) cos(theta), so (y / B)^2 = (x / A)^2 (1 - (x / A)^2)
      const double x = (s.p.x() - centre.x()) / 2.0;
      const double y = (s.p.y() - centre.y()) / (2 * half_y);
      EXPECT_NEAR(y * y, x * x * (1 - x * x), 1e-12);
      EXPECT_LT((eight.Sample(t + eight.period()).p - s.p).norm(), 1e-11);
    }
    ExpectConsistentDerivatives(eight, 3.0 + eight.period(), 1e-6, 41, "figure eight");
    std::printf("figure eight A 2 m, B %.1f m: period %.3f s, peak speed %.6f m/s\n", 2 * half_y,
                eight.period(), peaks.v);
  }
}

TEST(TrajectoryTest, FactoryBuildsEachType) {
  TrajectoryConfig c;
  c.centre = Eigen::Vector3d(0.1, 0.2, 0.3);
  c.yaw = 0.5;
  auto hold = MakeTrajectory(c);
  EXPECT_EQ(hold->Sample(4.0).p, c.centre);
  EXPECT_EQ(hold->Sample(4.0).yaw, 0.5);

  c.type = "circle";
  c.radius = 0.04;
  c.period = 8.0;
  c.ramp_time = 0.0;
  auto circle = MakeTrajectory(c);
  EXPECT_NEAR(circle->Sample(1.0).v.norm(), 2 * kPi * 0.04 / 8.0, 1e-15);
  EXPECT_LT((circle->Sample(9.0).p - circle->Sample(1.0).p).norm(), 1e-15);

  c.type = "figure8";
  c.radius = 1.0;
  c.radius_y = 0.5;
  c.period = 0.0;
  c.speed = 1.5;
  c.ramp_time = 1.0;
  c.start_time = 2.0;
  auto eight = MakeTrajectory(c);
  EXPECT_EQ(eight->Sample(1.0).p, eight->Sample(0.0).p);
  EXPECT_EQ(eight->Sample(2.0).p, eight->Sample(0.0).p);
  EXPECT_LT((eight->Sample(2.0).p - c.centre).norm(), 1e-15);
  EXPECT_GT(eight->Sample(2.5).v.norm(), 0.0);
  EXPECT_TRUE(std::isinf(eight->duration()));
  ExpectConsistentDerivatives(*eight, 8.0, 1e-6, 50, "figure eight, delayed");

  c.type = "waypoints";
  c.start_time = 1.0;
  c.waypoints = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 1)};
  c.v_max = 0.5;
  c.a_max = 1.0;
  auto wp = MakeTrajectory(c);
  const PointToPoint direct(c.waypoints, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(wp->duration(), 1.0 + direct.duration());
  EXPECT_EQ(wp->Sample(wp->duration()).p, c.waypoints.back());
  EXPECT_EQ(wp->Sample(0.5).p, c.waypoints.front());
}

TEST(TrajectoryTest, BadConfigsNameTheField) {
  auto message = [](const std::function<void(TrajectoryConfig&)>& edit,
                    const std::string& key = "trajectory") {
    TrajectoryConfig c;
    edit(c);
    return ErrorOf([&] { (void)MakeTrajectory(c, key); });
  };
  auto circle = [](TrajectoryConfig& c) {
    c.type = "circle";
    c.radius = 0.05;
    c.speed = 0.05;
  };
  auto waypoints = [](TrajectoryConfig& c) {
    c.type = "waypoints";
    c.waypoints = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  };
  EXPECT_EQ(message(circle), "");
  EXPECT_EQ(message(waypoints), "");
  EXPECT_NE(message([](TrajectoryConfig& c) { c.type = "spiral"; }).find("trajectory.type"),
            std::string::npos);
  const std::vector<std::pair<std::function<void(TrajectoryConfig&)>, std::string>> cases = {
      {[&](TrajectoryConfig& c) {
         circle(c);
         c.radius = 0;
       },
       "trajectory.radius must be > 0"},
      {[&](TrajectoryConfig& c) {
         circle(c);
         c.speed = 0;
       },
       "trajectory.speed or trajectory.period must be > 0"},
      {[&](TrajectoryConfig& c) {
         circle(c);
         c.speed = -1;
       },
       "key 'trajectory.speed' value '-1'"},
      {[&](TrajectoryConfig& c) {
         circle(c);
         c.period = -2;
       },
       "key 'trajectory.period' value '-2'"},
      {[&](TrajectoryConfig& c) {
         circle(c);
         c.period = 3;
       },
       "trajectory.speed and"},
      {[&](TrajectoryConfig& c) {
         circle(c);
         c.normal.setZero();
       },
       "trajectory.normal"},
      {[&](TrajectoryConfig& c) {
         circle(c);
         c.ramp_time = -1;
       },
       "trajectory.ramp_time"},
      {[&](TrajectoryConfig& c) {
         circle(c);
         c.type = "figure8";
         c.radius_y = -1;
       },
       "trajectory.radius_y"},
      {[&](TrajectoryConfig& c) {
         waypoints(c);
         c.waypoints.clear();
       },
       "trajectory.waypoints"},
      {[&](TrajectoryConfig& c) {
         waypoints(c);
         c.waypoints[1].x() = std::nan("");
       },
       "key 'trajectory.waypoints' value '0,0,0; nan,0,0'"},
      {[&](TrajectoryConfig& c) {
         waypoints(c);
         c.v_max = 0;
       },
       "key 'trajectory.v_max' value '0'"},
      {[&](TrajectoryConfig& c) {
         waypoints(c);
         c.a_max = -1;
       },
       "key 'trajectory.a_max' value '-1'"},
      {[&](TrajectoryConfig& c) {
         waypoints(c);
         c.j_max = -1;
       },
       "trajectory.j_max"},
      {[&](TrajectoryConfig& c) {
         waypoints(c);
         c.dwell = -1;
       },
       "trajectory.dwell"},
      {[&](TrajectoryConfig& c) {
         waypoints(c);
         c.cyclic = true;
         c.waypoints = {Eigen::Vector3d::Zero()};
       },
       "trajectory.cyclic"},
      {[&](TrajectoryConfig& c) { c.start_time = -1; }, "trajectory.start_time"},
      {[&](TrajectoryConfig& c) { c.centre.x() = std::nan(""); }, "trajectory.centre"},
  };
  for (const auto& [edit, expected] : cases) {
    const std::string got = message(edit);
    EXPECT_NE(got.find(expected), std::string::npos)
        << "expected '" << expected << "', got '" << got << "'";
  }
  // the key prefix is the caller's
  EXPECT_NE(message(
                [&](TrajectoryConfig& c) {
                  circle(c);
                  c.radius = -1;
                },
                "effector_trajectory")
                .find("effector_trajectory.radius"),
            std::string::npos);
  // the classes validate their own arguments too
  EXPECT_THROW(Circle(Eigen::Vector3d::Zero(), 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(FigureEight(Eigen::Vector3d::Zero(), 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(PointToPoint({}, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Hold(Eigen::Vector3d::Constant(std::nan(""))), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::control
