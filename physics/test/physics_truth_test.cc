// Physics truths of validation.md: hover, momentum, reaction, loop closure, kinematics,
// arm disabled, ground, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "common/random_stream.h"
#include "kinematics/delta_kinematics.h"
#include "physics/aerial_manipulator.h"
#include "physics/test/physics_test_support.h"

namespace deltabench::physics {
namespace {

using testing::DefaultConfig;
using testing::Measured;
using testing::SinusoidRates;

/// The total mass [kg] the config describes, summed here from its parts (not from the
/// model): base + 3 (servo + upper arm + 2 rods) + platform + payload.
double PartsMass(const VehicleConfig& config) {
  double m = config.quad.mass;
  if (config.arm.enabled) {
    const ArmConfig& a = config.arm;
    m += 3.0 * (a.servo_mass + a.upper_arm_mass + 2.0 * a.rod_mass) + a.platform_mass +
         config.payload.mass;
  }
  return m;
}

/// Motors at the model's hover speed: the total thrust's error relative to the weight of
/// the parts (*thrust_error), the force a hold constraint needs to keep the base still at
/// that speed relative to the weight (*hold_error, largest over 100 ticks), and the drift of
/// the free vehicle over 1 s (returned, m).
double HoverDrift(const VehicleConfig& config, double* thrust_error, double* hold_error) {
  const double weight = PartsMass(config) * config.world.gravity;
  AerialManipulator held(config, nullptr);
  held.SetMotorSpeeds(Eigen::Vector4d::Constant(held.HoverOmega()));
  held.HoldBase(true);
  *hold_error = 0.0;
  for (int k = 0; k < 100; ++k) {
    held.Step();
    *hold_error = std::max(*hold_error, held.BaseHoldForce().norm() / weight);
  }
  AerialManipulator sim(config, nullptr);
  sim.SetMotorSpeeds(Eigen::Vector4d::Constant(sim.HoverOmega()));
  *thrust_error = std::abs(sim.state().rotor_thrust.sum() - weight) / weight;
  const Eigen::Vector3d p0 = sim.state().p_WB;
  double drift = 0.0;
  for (int k = 0; k < 1000; ++k) {
    sim.Step();
    drift = std::max(drift, (sim.state().p_WB - p0).norm());
  }
  return drift;
}

/// HoverDrift of `config`, its three measures printed with names that start with `prefix`,
/// asserted (validation.md): thrust = weight within 0.1 %, so that nothing else holds the
/// vehicle up (hold force below 0.1 % of the weight), and a drift below 1 mm over 1 s.
void ExpectHover(const VehicleConfig& config, const std::string& prefix) {
  double thrust_error = 0.0;
  double hold_error = 0.0;
  const double drift = HoverDrift(config, &thrust_error, &hold_error);
  Measured(prefix + "hover_thrust_vs_weight_rel_error", thrust_error, "");
  Measured(prefix + "hover_hold_force_vs_weight", hold_error, "");
  Measured(prefix + "hover_drift_1s", drift, "m");
  EXPECT_LT(thrust_error, 1e-3);
  EXPECT_LT(hold_error, 1e-3);
  EXPECT_LT(drift, 1e-3);
}

// the truths hold with both constraint solvers (world.solver): the structured one and
// Bullet's dense MLCP it replaced
class PhysicsTruth : public ::testing::TestWithParam<ConstraintSolver> {
 protected:
  [[nodiscard]] VehicleConfig Config(double payload_mass) const {
    VehicleConfig config = DefaultConfig(payload_mass);
    config.world.solver = GetParam();
    return config;
  }
};

std::string SolverName(ConstraintSolver s) { return NameOf(kConstraintSolvers, s); }

TEST_P(PhysicsTruth, HoverEquilibrium) {
  VehicleConfig ideal = Config(0.2);
  ideal.arm.servo.model = ServoModel::kIdeal;
  ExpectHover(ideal, "ideal_servo_");
  const VehicleConfig config = Config(0.2);
  AerialManipulator sim(config, nullptr);
  // the masses the model reports add up over its bodies, to the sum of the config's parts
  double body_mass = 0.0;
  for (const BodyPose& b : sim.BodyPoses()) body_mass += b.mass;
  EXPECT_NEAR(PartsMass(config), 1.382 + 0.2, 1e-12);  // model.md: 1.382 kg with the arm
  EXPECT_NEAR(sim.TotalMass(), PartsMass(config), 1e-12);
  EXPECT_NEAR(body_mass, PartsMass(config), 1e-12);
  EXPECT_EQ(sim.BodyPoses().size(), 12u);
  ExpectHover(config, "");
}

TEST_P(PhysicsTruth, ArmDisabledHover) {
  VehicleConfig config = Config(0.0);
  config.arm.enabled = false;
  AerialManipulator sim(config, nullptr);
  EXPECT_NEAR(sim.TotalMass(), PartsMass(config), 1e-12);
  EXPECT_EQ(sim.BodyPoses().size(), 1u);
  ExpectHover(config, "arm_disabled_");

  // and it flies: more thrust lifts it (body drag off to compare with T - m g exactly)
  config.quad.body_drag = 0.0;
  AerialManipulator up(config, nullptr);
  up.SetMotorSpeeds(Eigen::Vector4d::Constant(1.05 * up.HoverOmega()));
  for (int k = 0; k < 500; ++k) up.Step();
  const double a_expected = (1.05 * 1.05 - 1.0) * config.world.gravity;
  EXPECT_NEAR(up.state().a_WB.z(), a_expected, 1e-6 * a_expected + 1e-9);
}

// the truths of the linkage hold for both models of the lower arms, both servo models and
// both constraint solvers
class PhysicsTruthLinkage
    : public ::testing::TestWithParam<std::tuple<LowerArmModel, ServoModel, ConstraintSolver>> {
 protected:
  [[nodiscard]] VehicleConfig Config() const {
    VehicleConfig config = DefaultConfig(0.2);
    config.arm.lower_arm_model = std::get<0>(GetParam());
    config.arm.servo.model = std::get<1>(GetParam());
    config.world.solver = std::get<2>(GetParam());
    return config;
  }
};

TEST_P(PhysicsTruthLinkage, MomentumConservedWithArmMoving) {
  VehicleConfig config = Config();
  // still air exerts drag on moving bodies: turn aerodynamics off for a closed system
  config.aero.air_density = 0.0;
  config.quad.body_drag = 0.0;
  AerialManipulator sim(config, nullptr);
  sim.EnableGravity(false);
  sim.SetMotorSpeeds(Eigen::Vector4d::Zero());
  const Eigen::Vector3d com0 = sim.SystemCom();
  const Eigen::Vector3d phase{0.0, 2.0 * M_PI / 3.0, 4.0 * M_PI / 3.0};
  double com_motion = 0.0;
  double base_motion = 0.0;
  double momentum = 0.0;
  const Eigen::Vector3d p0 = sim.state().p_WB;
  for (int k = 0; k < 10000; ++k) {
    sim.SetServoVelocityCommands(SinusoidRates(sim.state().t, 0.3, 2.0, phase));
    sim.Step();
    com_motion = std::max(com_motion, (sim.SystemCom() - com0).norm());
    base_motion = std::max(base_motion, (sim.state().p_WB - p0).norm());
    momentum = std::max(momentum, sim.SystemMomentum().norm());
  }
  Measured("momentum_com_motion_10s", com_motion, "m");
  Measured("momentum_base_motion_10s", base_motion, "m");
  Measured("momentum_max_linear_momentum", momentum, "kg m/s");
  EXPECT_LT(com_motion, 1e-4);
  // the arm really moved the base (the test is not vacuous)
  EXPECT_GT(base_motion, 1e-3);
  EXPECT_EQ(sim.solver_fallbacks(), 0);
}

TEST_P(PhysicsTruthLinkage, ReactionOnHeldBaseMatchesMomentumBalance) {
  VehicleConfig config = Config();
  AerialManipulator sim(config, nullptr);
  sim.SetMotorSpeeds(Eigen::Vector4d::Zero());
  sim.HoldBase(true);
  for (int k = 0; k < 100; ++k) sim.Step();
  // static hold force: the whole weight
  const Eigen::Vector3d f_static = sim.BaseHoldForce();
  const double weight = sim.TotalMass() * config.world.gravity;
  Measured("hold_static_force_rel_error",
           (f_static - Eigen::Vector3d(0.0, 0.0, weight)).norm() / weight, "");
  EXPECT_NEAR(f_static.z(), weight, 1e-6 * weight);

  // accelerate the payload: phases give a horizontal circle plus a vertical part
  const Eigen::Vector3d phase{0.0, 2.0 * M_PI / 3.0, 4.0 * M_PI / 3.0};
  const double t0 = sim.state().t;
  std::vector<BodyPose> prev = sim.BodyPoses();
  double peak = 0.0;
  double worst = 0.0;
  double worst_at_peak = 0.0;
  std::vector<Eigen::Vector3d> ma;
  std::vector<Eigen::Vector3d> df;
  for (int k = 0; k < 2000; ++k) {
    const double t = sim.state().t - t0;
    Eigen::Vector3d rates = SinusoidRates(t, 0.3, 2.0, phase);
    rates += SinusoidRates(t, 0.2, 3.0, Eigen::Vector3d::Zero());
    sim.SetServoVelocityCommands(rates);
    sim.Step();
    const std::vector<BodyPose> now = sim.BodyPoses();
    Eigen::Vector3d sum_ma = Eigen::Vector3d::Zero();
    for (std::size_t b = 0; b < now.size(); ++b) {
      sum_ma += now[b].mass * (now[b].v_W - prev[b].v_W) / config.world.dt;
    }
    prev = now;
    if (k < 200) continue;  // past the start of the motion
    ma.push_back(sum_ma);
    // external forces: hold, gravity (in f_static) and the drag of still air on the arm
    df.push_back(sim.BaseHoldForce() - f_static + sim.state().aero_force_W);
    peak = std::max(peak, sum_ma.norm());
  }
  for (std::size_t k = 0; k < ma.size(); ++k) {
    const double err = (df[k] - ma[k]).norm();
    worst = std::max(worst, err);
    if (ma[k].norm() > 0.8 * peak) worst_at_peak = std::max(worst_at_peak, err / ma[k].norm());
  }
  // the reaction on the base is -(hold force - static) = -sum m_i a_i
  Measured("reaction_peak_sum_m_a", peak, "N");
  Measured("reaction_rel_error_at_peaks", worst_at_peak, "");
  Measured("reaction_max_abs_error", worst, "N");
  EXPECT_GT(peak, 0.05);
  EXPECT_LT(worst_at_peak, 0.05);
  EXPECT_LT(worst, 0.05 * peak);
  EXPECT_EQ(sim.solver_fallbacks(), 0);
}

TEST_P(PhysicsTruthLinkage, LoopClosureUnderFastMotion) {
  VehicleConfig config = Config();
  AerialManipulator sim(config, nullptr);
  sim.HoldBase(true);
  const Eigen::Vector3d phase{0.0, 2.0 * M_PI / 3.0, 4.0 * M_PI / 3.0};
  double gap = 0.0;
  double tilt = 0.0;
  double peak_rate = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double t = sim.state().t;
    Eigen::Vector3d rates = SinusoidRates(t, 0.3, 2.0, phase);
    rates += SinusoidRates(t, 0.15, 3.3, Eigen::Vector3d(0.5, 1.0, 2.0));
    sim.SetServoVelocityCommands(rates);
    sim.Step();
    gap = std::max(gap, sim.state().closure_error);
    tilt = std::max(tilt, sim.state().platform_tilt);
    peak_rate = std::max(peak_rate, sim.state().servo_q_dot.cwiseAbs().maxCoeff());
  }
  Measured("closure_max_gap_10s", gap, "m");
  Measured("closure_max_platform_tilt_10s", tilt, "rad");
  Measured("closure_peak_servo_rate", peak_rate, "rad/s");
  Measured("closure_solver_fallbacks", static_cast<double>(sim.solver_fallbacks()), "");
  EXPECT_GT(peak_rate, 3.0);
  EXPECT_LT(gap, 5e-5);
  EXPECT_LT(tilt, 1e-3);
  EXPECT_EQ(sim.solver_fallbacks(), 0);
}

INSTANTIATE_TEST_SUITE_P(
    LowerArms, PhysicsTruthLinkage,
    ::testing::Combine(::testing::Values(LowerArmModel::kEquivalentRod, LowerArmModel::kTwoRods),
                       ::testing::Values(ServoModel::kDcMotor, ServoModel::kIdeal),
                       ::testing::Values(ConstraintSolver::kStructured, ConstraintSolver::kMlcp)),
    [](const ::testing::TestParamInfo<std::tuple<LowerArmModel, ServoModel, ConstraintSolver>>&
           param) {
      return std::string(NameOf(kLowerArmModels, std::get<0>(param.param))) + "_" +
             std::string(NameOf(kServoModels, std::get<1>(param.param))) + "_" +
             SolverName(std::get<2>(param.param));
    });

TEST_P(PhysicsTruth, KinematicsConsistentAtRandomPoses) {
  VehicleConfig config = Config(0.2);
  // an exact velocity source, so that the P loop below converges to 1e-3 rad; the motor's
  // backlash leaves it a few mrad off (servo_actuator_test)
  config.arm.servo.model = ServoModel::kIdeal;
  const kinematics::DeltaKinematics kin(config.arm.geometry);
  AerialManipulator sim(config, nullptr);
  // built at the closed-form pose: joint readback and platform agree exactly at t = 0
  EXPECT_LT((sim.state().servo_q - config.arm.q_initial).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((sim.state().p_AE - kin.Forward(config.arm.q_initial)).norm(), 1e-9);

  sim.EnableGravity(false);
  sim.HoldBase(true);
  RandomStream rng(20240601, streams::kParameters);
  double worst = 0.0;
  double worst_q = 0.0;
  int poses = 0;
  while (poses < 6) {
    const Eigen::Vector3d q_target{rng.Uniform(-0.3, 1.1), rng.Uniform(-0.3, 1.1),
                                   rng.Uniform(-0.3, 1.1)};
    const auto p = kin.TryForward(q_target);
    if (!p || !kin.InWorkspace(*p)) continue;
    ++poses;
    // drive the servos there with a P loop on the true joint angle
    for (int k = 0; k < 600; ++k) {
      const Eigen::Vector3d rate =
          (20.0 * (q_target - sim.state().servo_q)).cwiseMax(-7.0).cwiseMin(7.0);
      sim.SetServoVelocityCommands(rate);
      sim.Step();
    }
    const Eigen::Vector3d q = sim.state().servo_q;
    worst_q = std::max(worst_q, (q - q_target).cwiseAbs().maxCoeff());
    worst = std::max(worst, (kin.Forward(q) - sim.state().p_AE).norm());
  }
  Measured("kinematics_fk_vs_bullet_max", worst, "m");
  Measured("kinematics_q_tracking_max", worst_q, "rad");
  EXPECT_LT(worst_q, 1e-3);  // the loop converged: q's sign matches the servo's
  EXPECT_LT(worst, 1e-4);
}

TEST_P(PhysicsTruth, GroundContactComesToRest) {
  for (const bool arm : {false, true}) {
    VehicleConfig config = Config(0.0);
    config.arm.enabled = arm;
    config.world.initial_position = Eigen::Vector3d(0.0, 0.0, 0.2);
    AerialManipulator sim(config, nullptr);
    EXPECT_FALSE(sim.state().ground_contact);
    for (int k = 0; k < 2000; ++k) sim.Step();
    const TruthState& s = sim.state();
    const double half_height = 0.5 * config.quad.collision_box.z();
    Measured(arm ? "ground_rest_speed_with_arm" : "ground_rest_speed", s.v_WB.norm(), "m/s");
    Measured(arm ? "ground_rest_height_error_with_arm" : "ground_rest_height_error",
             s.p_WB.z() - half_height, "m");
    EXPECT_TRUE(s.ground_contact);
    EXPECT_LT(s.v_WB.norm(), 1e-3);
    EXPECT_LT(s.omega_B.norm(), 1e-2);
    EXPECT_NEAR(s.p_WB.z(), half_height, 2e-3);
    EXPECT_LT(std::abs(s.p_WB.x()) + std::abs(s.p_WB.y()), 1e-3);
    EXPECT_EQ(sim.solver_fallbacks(), 0);
  }
}

TEST_P(PhysicsTruth, LandsOnPayloadWithoutSolverFallback) {
  // the payload under the arm touches the ground first; the vehicle settles on it
  VehicleConfig config = Config(0.2);
  config.world.initial_position = Eigen::Vector3d(0.0, 0.0, 0.35);
  AerialManipulator sim(config, nullptr);
  double gap = 0.0;
  for (int k = 0; k < 3000; ++k) {
    sim.Step();
    gap = std::max(gap, sim.state().closure_error);
  }
  const TruthState& s = sim.state();
  Measured("landing_on_payload_max_gap", gap, "m");
  Measured("landing_on_payload_rest_speed", s.v_WB.norm(), "m/s");
  EXPECT_TRUE(s.ground_contact);
  EXPECT_LT(s.v_WB.norm(), 1e-3);
  EXPECT_LT(s.closure_error, 1e-5);
  EXPECT_EQ(sim.solver_fallbacks(), 0);
}

TEST_P(PhysicsTruth, Deterministic) {
  const VehicleConfig config = Config(0.2);
  AerialManipulator a(config, nullptr);
  AerialManipulator b(config, nullptr);
  for (AerialManipulator* sim : {&a, &b}) {
    sim->SetMotorSpeeds(Eigen::Vector4d(600.0, 620.0, 600.0, 610.0));
    for (int k = 0; k < 500; ++k) {
      sim->SetServoVelocityCommands(Eigen::Vector3d(1.0, -0.5, 0.2) * std::sin(0.01 * k));
      sim->Step();
    }
  }
  EXPECT_EQ(a.state().p_WB, b.state().p_WB);
  EXPECT_EQ(a.state().q_WB.coeffs(), b.state().q_WB.coeffs());
  EXPECT_EQ(a.state().servo_q, b.state().servo_q);
  EXPECT_EQ(a.state().p_WE, b.state().p_WE);
}

INSTANTIATE_TEST_SUITE_P(Solvers, PhysicsTruth,
                         ::testing::Values(ConstraintSolver::kStructured, ConstraintSolver::kMlcp),
                         [](const ::testing::TestParamInfo<ConstraintSolver>& param) {
                           return SolverName(param.param);
                         });

}  // namespace
}  // namespace deltabench::physics
