// The two models of the lower arms (physics/vehicle_config.h, LowerArmModel) move alike:
// the equivalent rod (one body per parallelogram, platform orientation held to the base)
// against both rods of every parallelogram as bodies, driven by the same servo commands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "physics/aerial_manipulator.h"
#include "physics/test/physics_test_support.h"

namespace deltabench::physics {
namespace {

using testing::DefaultConfig;
using testing::Measured;
using testing::SinusoidRates;

// what one run of a model records per tick
struct Trace {
  std::vector<Eigen::Vector3d> p_WE;
  std::vector<Eigen::Vector3d> p_WB;
  std::vector<Eigen::Quaterniond> q_WB;
  std::vector<Eigen::Vector3d> servo_torque;
  std::vector<Eigen::Vector3d> hold_force;
  std::vector<Eigen::Vector3d> hold_torque;
  double max_gap{0.0};
  int ticks_at_stop{0};
  long fallbacks{0};
};

// The arm swinging at 2 Hz (servo rates up to 4.4 rad/s, inside the servos' acceleration
// limit) for `ticks`, the base held or free. The servos stay off their stops: at a stop the
// hinge's row is the stop or the motor depending on a comparison of the hinge angle with
// the stop, which two models equal to round-off may decide differently.
Trace Drive(VehicleConfig config, LowerArmModel model, bool hold, int ticks) {
  config.arm.lower_arm_model = model;
  AerialManipulator sim(config, nullptr);
  sim.SetMotorSpeeds(Eigen::Vector4d::Zero());
  if (hold) {
    sim.HoldBase(true);
  } else {
    sim.EnableGravity(false);
  }
  const Eigen::Vector3d phase{0.0, 2.0 * M_PI / 3.0, 4.0 * M_PI / 3.0};
  Trace trace;
  for (int k = 0; k < ticks; ++k) {
    const double t = sim.state().t;
    sim.SetServoVelocityCommands(SinusoidRates(t, 0.35, 2.0, phase));
    sim.Step();
    const TruthState& s = sim.state();
    trace.p_WE.push_back(s.p_WE);
    trace.p_WB.push_back(s.p_WB);
    trace.q_WB.push_back(s.q_WB);
    trace.servo_torque.push_back(s.servo_torque);
    trace.hold_force.push_back(sim.BaseHoldForce());
    trace.hold_torque.push_back(sim.BaseHoldTorque());
    trace.max_gap = std::max(trace.max_gap, s.closure_error);
    for (bool at_stop : s.servo_at_stop) trace.ticks_at_stop += at_stop ? 1 : 0;
  }
  trace.fallbacks = sim.solver_fallbacks();
  return trace;
}

// largest |a_k - b_k| and largest |b_k| over the ticks
std::pair<double, double> MaxDifference(const std::vector<Eigen::Vector3d>& a,
                                        const std::vector<Eigen::Vector3d>& b) {
  double diff = 0.0;
  double peak = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    diff = std::max(diff, (a[k] - b[k]).norm());
    peak = std::max(peak, b[k].norm());
  }
  return {diff, peak};
}

TEST(LinkageModels, SameMotionAndLoadsWithTheBaseHeld) {
  VehicleConfig config = DefaultConfig(0.2);
  const Trace eq = Drive(config, LowerArmModel::kEquivalentRod, true, 3000);
  const Trace two = Drive(config, LowerArmModel::kTwoRods, true, 3000);
  const auto [d_p, p_peak] = MaxDifference(eq.p_WE, two.p_WE);
  const auto [d_tau, tau_peak] = MaxDifference(eq.servo_torque, two.servo_torque);
  const auto [d_f, f_peak] = MaxDifference(eq.hold_force, two.hold_force);
  const auto [d_m, m_peak] = MaxDifference(eq.hold_torque, two.hold_torque);
  Measured("linkage_held_effector_position_diff", d_p, "m");
  Measured("linkage_held_servo_torque_diff", d_tau, "N m");
  Measured("linkage_held_servo_torque_peak", tau_peak, "N m");
  Measured("linkage_held_base_force_diff", d_f, "N");
  Measured("linkage_held_base_force_peak", f_peak, "N");
  Measured("linkage_held_base_torque_diff", d_m, "N m");
  Measured("linkage_held_base_torque_peak", m_peak, "N m");
  Measured("linkage_held_gap_equivalent_rod", eq.max_gap, "m");
  Measured("linkage_held_gap_two_rods", two.max_gap, "m");
  EXPECT_GT(tau_peak, 0.05);  // the servos really worked
  EXPECT_EQ(two.ticks_at_stop, 0);
  // the base does not turn: the models agree to round-off
  EXPECT_LT(d_p, 1e-9);
  EXPECT_LT(d_tau, 1e-6 * tau_peak);
  EXPECT_LT(d_f, 1e-6 * f_peak);
  EXPECT_LT(d_m, 1e-6 * m_peak);
  EXPECT_EQ(eq.fallbacks, 0);
  EXPECT_EQ(two.fallbacks, 0);
}

TEST(LinkageModels, SameMotionOfTheFreeVehicle) {
  VehicleConfig config = DefaultConfig(0.2);
  config.aero.air_density = 0.0;
  config.quad.body_drag = 0.0;
  const Trace eq = Drive(config, LowerArmModel::kEquivalentRod, false, 5000);
  const Trace two = Drive(config, LowerArmModel::kTwoRods, false, 5000);
  const auto [d_b, b_peak] = MaxDifference(eq.p_WB, two.p_WB);
  const auto [d_p, p_peak] = MaxDifference(eq.p_WE, two.p_WE);
  double d_att = 0.0;
  double att_peak = 0.0;
  for (std::size_t k = 0; k < eq.q_WB.size(); ++k) {
    d_att = std::max(d_att, eq.q_WB[k].angularDistance(two.q_WB[k]));
    att_peak = std::max(att_peak, two.q_WB[k].angularDistance(two.q_WB.front()));
  }
  const double base_travel = (two.p_WB.back() - two.p_WB.front()).norm();
  Measured("linkage_free_base_position_diff", d_b, "m");
  Measured("linkage_free_base_attitude_diff", d_att, "rad");
  Measured("linkage_free_base_attitude_swing", att_peak, "rad");
  Measured("linkage_free_effector_position_diff", d_p, "m");
  Measured("linkage_free_base_travel", base_travel, "m");
  // the base turns: the equivalent rod leaves out the kinetic energy of the rods' spacing
  // turning with it (m_rod w^2 / 4 per arm, 5e-7 kg m^2 against the base's 1e-2)
  EXPECT_GT(att_peak, 1e-2);  // the arm really swung the base
  EXPECT_EQ(two.ticks_at_stop, 0);
  EXPECT_LT(d_b, 1e-6);
  EXPECT_LT(d_att, 1e-3 * att_peak);
  EXPECT_LT(d_p, 1e-5);
}

}  // namespace
}  // namespace deltabench::physics
