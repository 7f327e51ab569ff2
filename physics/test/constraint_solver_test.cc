// The structured constraint solver against Bullet's dense MLCP (world.solver): the same
// rows, the same solution up to rounding, the pattern rebuilt only when the rows change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "physics/aerial_manipulator.h"
#include "physics/test/physics_test_support.h"

namespace deltabench::physics {
namespace {

using testing::DefaultConfig;
using testing::Measured;
using testing::SinusoidRates;

// largest differences between the two solvers flying the same inputs
struct Difference {
  double position{0.0};  // m, base and end effector
  double closure{0.0};   // m, the closure errors' difference
  double closure_max{0.0};
  double hold_force{0.0};  // N, the held base's reaction
  double servo_torque{0.0};
  long fallbacks{0};
};

Difference Fly(VehicleConfig config, bool hold, int ticks, double amplitude) {
  config.world.solver = ConstraintSolver::kStructured;
  AerialManipulator a(config, nullptr);
  config.world.solver = ConstraintSolver::kMlcp;
  AerialManipulator b(config, nullptr);
  Difference d;
  const Eigen::Vector3d phase{0.0, 2.0 * M_PI / 3.0, 4.0 * M_PI / 3.0};
  for (AerialManipulator* sim : {&a, &b}) {
    sim->SetMotorSpeeds(Eigen::Vector4d::Constant(sim->HoverOmega()));
    sim->HoldBase(hold);
  }
  for (int k = 0; k < ticks; ++k) {
    for (AerialManipulator* sim : {&a, &b}) {
      sim->SetServoVelocityCommands(SinusoidRates(sim->state().t, amplitude, 2.0, phase));
      sim->Step();
    }
    const TruthState& s = a.state();
    const TruthState& t = b.state();
    d.position = std::max({d.position, (s.p_WB - t.p_WB).norm(), (s.p_WE - t.p_WE).norm()});
    d.closure = std::max(d.closure, std::abs(s.closure_error - t.closure_error));
    d.closure_max = std::max(d.closure_max, t.closure_error);
    d.servo_torque =
        std::max(d.servo_torque, (s.servo_torque - t.servo_torque).cwiseAbs().maxCoeff());
    if (hold) d.hold_force = std::max(d.hold_force, (a.BaseHoldForce() - b.BaseHoldForce()).norm());
  }
  d.fallbacks = a.solver_fallbacks() + b.solver_fallbacks();
  return d;
}

void ExpectAgree(const Difference& d, const std::string& name) {
  Measured(name + "_position_diff", d.position, "m");
  Measured(name + "_closure_diff", d.closure, "m");
  Measured(name + "_hold_force_diff", d.hold_force, "N");
  Measured(name + "_servo_torque_diff", d.servo_torque, "N m");
  // the rounding of two factorisations of the same matrix, carried by 1 to 2 s of motion
  EXPECT_LT(d.position, 1e-9);
  EXPECT_LT(d.closure, 1e-10 + 1e-3 * d.closure_max);
  EXPECT_LT(d.hold_force, 1e-6);
  EXPECT_LT(d.servo_torque, 1e-6);
  EXPECT_EQ(d.fallbacks, 0);
}

TEST(ConstraintSolver, AgreesWithTheDenseMlcpOnTheHeldBase) {
  for (const ServoModel servo : {ServoModel::kDcMotor, ServoModel::kIdeal}) {
    for (const LowerArmModel arm : {LowerArmModel::kEquivalentRod, LowerArmModel::kTwoRods}) {
      VehicleConfig config = DefaultConfig(0.2);
      config.arm.servo.model = servo;
      config.arm.lower_arm_model = arm;
      ExpectAgree(Fly(config, true, 2000, 0.3),
                  "held_" + NameOf(kServoModels, servo) + "_" + NameOf(kLowerArmModels, arm));
    }
  }
}

TEST(ConstraintSolver, AgreesWithTheDenseMlcpInFlight) {
  VehicleConfig config = DefaultConfig(0.2);
  config.world.ground = false;
  ExpectAgree(Fly(config, false, 1000, 0.3), "free");
}

// Every step's rows solved both ways (AerialManipulator::CrossCheckSolver): the structured
// solve against btMLCPSolver's dense matrix and the Dantzig on all rows, on the same rows.
// Where a one-sided row appears (a joint reaching its stop, a contact) whether it is in a
// step's solve depends on the last bits of the state, so two runs may differ there by one
// step's motion (a stop then catches up at the joint's error reduction, 0.8 per step):
// these cases are compared step by step on the same rows instead.
void ExpectSameImpulses(AerialManipulator* sim, int ticks, double amplitude,
                        const std::string& name, int* bounded) {
  sim->CrossCheckSolver(true);
  const Eigen::Vector3d phase{0.0, 2.0 * M_PI / 3.0, 4.0 * M_PI / 3.0};
  *bounded = 0;
  for (int k = 0; k < ticks; ++k) {
    sim->SetServoVelocityCommands(SinusoidRates(sim->state().t, amplitude, 2.0, phase));
    sim->Step();
    *bounded = std::max(*bounded, sim->solver_bounded_rows());
  }
  const AerialManipulator::SolverCrossCheck c = sim->solver_cross_check();
  Measured(name + "_impulse_diff", c.impulse_difference, "N s");
  Measured(name + "_impulse_max", c.impulse_max, "N s");
  Measured(name + "_bounded_rows_max", *bounded, "");
  EXPECT_EQ(c.steps, ticks);
  EXPECT_EQ(c.failures, 0);
  EXPECT_LT(c.impulse_difference, 1e-9 * c.impulse_max);
  EXPECT_EQ(sim->solver_fallbacks(), 0);
}

TEST(ConstraintSolver, SameImpulsesAtTheStops) {
  // the ideal servo driven into its stops: the hinges' limit rows enter the solve (bounded,
  // on the Schur complement, with the motor rows)
  VehicleConfig config = DefaultConfig(0.2);
  config.world.ground = false;
  config.arm.servo.model = ServoModel::kIdeal;
  AerialManipulator sim(config, nullptr);
  sim.SetMotorSpeeds(Eigen::Vector4d::Constant(sim.HoverOmega()));
  sim.HoldBase(true);
  int bounded = 0;
  ExpectSameImpulses(&sim, 1500, 1.2, "stops", &bounded);
  EXPECT_GT(bounded, 0);
  // and the dc_motor servo, whose hinges have rows at the stops only
  config.arm.servo.model = ServoModel::kDcMotor;
  AerialManipulator dc(config, nullptr);
  dc.SetMotorSpeeds(Eigen::Vector4d::Constant(dc.HoverOmega()));
  dc.HoldBase(true);
  ExpectSameImpulses(&dc, 1500, 1.2, "dc_motor_stops", &bounded);
  EXPECT_GT(bounded, 0);
}

TEST(ConstraintSolver, SameImpulsesOnTheGround) {
  // contacts and their friction rows: the vehicle lands on its payload and settles
  VehicleConfig config = DefaultConfig(0.2);
  config.world.initial_position = Eigen::Vector3d(0.0, 0.0, 0.35);
  AerialManipulator sim(config, nullptr);
  int bounded = 0;
  ExpectSameImpulses(&sim, 3000, 0.0, "ground", &bounded);
  EXPECT_GT(bounded, 0);
  EXPECT_TRUE(sim.state().ground_contact);
  // the two solvers fly it alike (the contact events may fall a step apart: see above)
  config.world.solver = ConstraintSolver::kMlcp;
  AerialManipulator mlcp(config, nullptr);
  for (int k = 0; k < 3000; ++k) mlcp.Step();
  Measured("ground_rest_position_diff", (sim.state().p_WB - mlcp.state().p_WB).norm(), "m");
  EXPECT_LT((sim.state().p_WB - mlcp.state().p_WB).norm(), 1e-5);
}

TEST(ConstraintSolver, RowsAndRebuilds) {
  // the dc_motor servo drives the arm by external torques: no motor rows in the solve
  // (3 hinges x 5, 6 ball joints x 3, the platform's orientation 3)
  VehicleConfig config = DefaultConfig(0.0);
  config.world.ground = false;
  AerialManipulator dc(config, nullptr);
  for (int k = 0; k < 1000; ++k) dc.Step();
  EXPECT_EQ(dc.solver_rows(), 36);
  EXPECT_EQ(dc.solver_bounded_rows(), 0);
  EXPECT_EQ(dc.solver_pattern_builds(), 1);
  // the ideal servo is a torque-limited motor row per hinge
  config.arm.servo.model = ServoModel::kIdeal;
  AerialManipulator ideal(config, nullptr);
  for (int k = 0; k < 10; ++k) ideal.Step();
  EXPECT_EQ(ideal.solver_rows(), 39);
  EXPECT_EQ(ideal.solver_bounded_rows(), 3);
  EXPECT_EQ(ideal.solver_pattern_builds(), 1);
  // attaching a payload on a rigid link adds a ball joint's rows; releasing removes them
  config.arm.servo.model = ServoModel::kDcMotor;
  AerialManipulator sim(config, nullptr);
  sim.HoldBase(true);
  sim.Step();
  const long held = sim.solver_pattern_builds();
  const int rows = sim.solver_rows();
  payloads::PayloadSpec spec = DefaultConfig(0.2).payload;
  spec.attachment = payloads::Attachment::kCable;
  spec.cable_length = 0.3;
  spec.cable_model = payloads::CableModel::kRigidLink;
  sim.AttachPayload(spec);
  for (int k = 0; k < 100; ++k) sim.Step();
  EXPECT_EQ(sim.solver_rows(), rows + 3);
  EXPECT_EQ(sim.solver_pattern_builds(), held + 1);
  sim.ReleasePayload();
  for (int k = 0; k < 100; ++k) sim.Step();
  EXPECT_EQ(sim.solver_rows(), rows);
  EXPECT_EQ(sim.solver_pattern_builds(), held + 2);
  // the dense solver reports none
  config.world.solver = ConstraintSolver::kMlcp;
  AerialManipulator mlcp(config, nullptr);
  mlcp.Step();
  EXPECT_EQ(mlcp.solver_pattern_builds(), 0);
}

TEST(ConstraintSolver, FactorsAgree) {
  // the four factorisations of the equality rows give the same motion to rounding
  VehicleConfig config = DefaultConfig(0.2);
  config.world.ground = false;
  double worst = 0.0;
  for (const SolverFactor f :
       {SolverFactor::kDense, SolverFactor::kSparseGraph, SolverFactor::kSparseAmd}) {
    VehicleConfig other = config;
    other.world.solver_factor = f;
    AerialManipulator a(config, nullptr);
    AerialManipulator b(other, nullptr);
    const Eigen::Vector3d phase{0.0, 2.0, 4.0};
    for (int k = 0; k < 1000; ++k) {
      for (AerialManipulator* sim : {&a, &b}) {
        sim->SetMotorSpeeds(Eigen::Vector4d::Constant(sim->HoverOmega()));
        sim->SetServoVelocityCommands(SinusoidRates(sim->state().t, 0.3, 2.0, phase));
        sim->Step();
      }
      worst = std::max(worst, (a.state().p_WE - b.state().p_WE).norm());
    }
    EXPECT_EQ(b.solver_fallbacks(), 0);
  }
  Measured("factors_effector_diff", worst, "m");
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace deltabench::physics
