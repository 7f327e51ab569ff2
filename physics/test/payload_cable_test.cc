// A payload suspended on a cable: small-amplitude swing period against the pendulum
// formulas with the base held, and the cable's constraint error / stretch.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "physics/aerial_manipulator.h"
#include "physics/test/physics_test_support.h"

namespace deltabench::physics {
namespace {

using testing::DefaultConfig;
using testing::Measured;

constexpr double kLength = 0.3;   // m
constexpr double kRadius = 0.02;  // m
constexpr double kMass = 0.2;     // kg

VehicleConfig CableConfig(payloads::CableModel model) {
  VehicleConfig config = DefaultConfig(kMass);
  config.payload.radius = kRadius;
  config.payload.attachment = payloads::Attachment::kCable;
  config.payload.cable_length = kLength;
  config.payload.cable_model = model;
  config.aero.air_density = 0.0;  // undamped swing
  config.world.ground = false;
  return config;
}

struct Swing {
  double period{0.0};     // s, mean of the upward zero crossings
  double amplitude{0.0};  // rad, largest cable angle from the vertical
  int crossings{0};
  double cable_error{0.0};                  // m, largest ball-joint gap (rigid link)
  double length_min{1e9}, length_max{0.0};  // m, anchor to payload centre of mass
};

// Kicks the payload sideways (about 3 degrees of swing) with the base held and measures the
// swing in x from the payload's position relative to the platform centre.
Swing MeasureSwing(const VehicleConfig& config, double kick, double seconds) {
  AerialManipulator sim(config, nullptr);
  sim.HoldBase(true);
  EXPECT_TRUE(sim.state().payload_attached);
  // hangs straight below the anchor at the start
  EXPECT_NEAR(sim.state().cable_length, kLength, 1e-12);
  for (int k = 0; k < 1000; ++k) sim.Step();  // a spring cable settles to its static stretch
  sim.KickPayload(Eigen::Vector3d(kick, 0.0, 0.0));
  Swing swing;
  std::vector<double> up;
  double x_prev = 0.0;
  double t_prev = sim.state().t;
  const int ticks = static_cast<int>(std::lround(seconds / config.world.dt));
  for (int k = 0; k < ticks; ++k) {
    sim.Step();
    const TruthState& s = sim.state();
    const Eigen::Vector3d d = s.p_WP - s.p_WE;
    const double x = d.x();
    swing.amplitude = std::max(swing.amplitude, std::atan2(std::abs(x), -d.z()));
    if (k > 0 && x_prev < 0.0 && x >= 0.0) {
      up.push_back(t_prev + (s.t - t_prev) * (-x_prev) / (x - x_prev));
    }
    x_prev = x;
    t_prev = s.t;
    swing.cable_error = std::max(swing.cable_error, s.cable_error);
    swing.length_min = std::min(swing.length_min, s.cable_length);
    swing.length_max = std::max(swing.length_max, s.cable_length);
  }
  swing.crossings = static_cast<int>(up.size());
  if (up.size() >= 2) {
    swing.period = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  }
  return swing;
}

TEST(PayloadCable, RigidLinkSwingPeriod) {
  const VehicleConfig config = CableConfig(payloads::CableModel::kRigidLink);
  const double g = config.world.gravity;
  const double simple = 2.0 * M_PI * std::sqrt(kLength / g);
  // compound pendulum: point mass at L plus the sphere's own inertia 2/5 m r^2
  const double compound =
      2.0 * M_PI * std::sqrt((kLength * kLength + 0.4 * kRadius * kRadius) / (g * kLength));
  const Swing s = MeasureSwing(config, 0.09, 6.0);
  Measured("rigid_link_period", s.period, "s");
  Measured("rigid_link_period_simple_formula", simple, "s");
  Measured("rigid_link_period_compound_formula", compound, "s");
  Measured("rigid_link_period_rel_error_vs_compound", std::abs(s.period - compound) / compound, "");
  Measured("rigid_link_amplitude", s.amplitude * 180.0 / M_PI, "deg");
  Measured("rigid_link_cable_error_max", s.cable_error, "m");
  Measured("rigid_link_length_range", s.length_max - s.length_min, "m");
  ASSERT_GE(s.crossings, 5);
  EXPECT_GT(s.amplitude, 1.0 * M_PI / 180.0);
  EXPECT_LT(s.amplitude, 5.0 * M_PI / 180.0);
  // the bound against 2 pi sqrt(L/g), and the compound formula it approximates
  EXPECT_NEAR(s.period, simple, 0.02 * simple);
  EXPECT_NEAR(s.period, compound, 0.005 * compound);
  EXPECT_LT(s.cable_error, 1e-6);
  EXPECT_LT(s.length_max - s.length_min, 2e-6);
}

TEST(PayloadCable, SpringDamperSwingPeriod) {
  VehicleConfig config = CableConfig(payloads::CableModel::kSpringDamper);
  const double g = config.world.gravity;
  const double k = config.payload.cable_stiffness;
  // point-mass pendulum on the statically stretched cable
  const double stretched = kLength + kMass * g / k;
  const double expected = 2.0 * M_PI * std::sqrt(stretched / g);
  const double simple = 2.0 * M_PI * std::sqrt(kLength / g);
  const Swing s = MeasureSwing(config, 0.09, 6.0);
  Measured("spring_cable_period", s.period, "s");
  Measured("spring_cable_period_expected", expected, "s");
  Measured("spring_cable_period_rel_error", std::abs(s.period - expected) / expected, "");
  Measured("spring_cable_amplitude", s.amplitude * 180.0 / M_PI, "deg");
  Measured("spring_cable_length_min", s.length_min, "m");
  Measured("spring_cable_length_max", s.length_max, "m");
  ASSERT_GE(s.crossings, 5);
  EXPECT_GT(s.amplitude, 1.0 * M_PI / 180.0);
  EXPECT_LT(s.amplitude, 5.0 * M_PI / 180.0);
  EXPECT_NEAR(s.period, simple, 0.02 * simple);
  EXPECT_NEAR(s.period, expected, 0.005 * expected);
  // the stretch stays at m g / k = 0.98 mm to within 5 % (the swing's centripetal load and
  // cos(theta) change it by a few micrometres)
  EXPECT_GT(s.length_min, kLength);
  EXPECT_LT(s.length_max - stretched, 0.05 * kMass * g / k);
  EXPECT_LT(stretched - s.length_min, 0.05 * kMass * g / k);
}

TEST(PayloadCable, AttachInFlightHangsBelowTheAnchorAndReleases) {
  VehicleConfig config = DefaultConfig(0.0);
  config.world.ground = false;
  AerialManipulator sim(config, nullptr);
  sim.HoldBase(true);
  sim.Step();
  payloads::PayloadSpec spec = CableConfig(payloads::CableModel::kRigidLink).payload;
  spec.cable_anchor = Eigen::Vector3d(0.0, 0.0, -0.01);
  sim.AttachPayload(spec);
  const TruthState& s = sim.state();
  const Eigen::Vector3d anchor = s.p_WE + s.q_WB.toRotationMatrix() * spec.cable_anchor;
  EXPECT_LT((s.p_WP - (anchor - kLength * Eigen::Vector3d::UnitZ())).norm(), 1e-12);
  bool cable = false;
  for (const BodyPose& b : sim.BodyPoses()) {
    if (b.name != "cable") continue;
    cable = true;
    EXPECT_NEAR(b.length, kLength, 1e-12);
    EXPECT_LT((b.q_W * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  }
  EXPECT_TRUE(cable);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    sim.Step();
    worst = std::max(worst, sim.state().cable_error);
  }
  Measured("attached_cable_error_max", worst, "m");
  EXPECT_LT(worst, 1e-6);
  sim.ReleasePayload();
  sim.Step();
  EXPECT_EQ(sim.state().cable_length, 0.0);
  for (const BodyPose& b : sim.BodyPoses()) EXPECT_NE(b.name, "cable");
}

}  // namespace
}  // namespace deltabench::physics
