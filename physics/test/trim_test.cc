// The trim solver (physics/trim.h): the still-air hover, the balance in a steady wind, and
// the moment balance against the Bullet world for an off-centre arm.

#include "physics/trim.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "physics/test/physics_test_support.h"
#include "wind/wind_field.h"

namespace deltabench::physics {
namespace {

using testing::DefaultConfig;
using testing::Measured;

double Yaw(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

double Tilt(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

TEST(TrimTest, NoWindGivesTheHoverSolution) {
  const VehicleConfig config = DefaultConfig(0.2);
  const TrimSolution s = SolveTrim(config, Eigen::Vector3d::Zero(), config.world.gravity);
  ASSERT_TRUE(s.converged);
  const AerialManipulator sim(config, nullptr);
  EXPECT_NEAR(s.total_mass, sim.TotalMass(), 1e-12);
  EXPECT_LT(Tilt(s.q_WB), 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.motor_omega(i), sim.HoverOmega(), 1e-9);
  EXPECT_NEAR(s.thrust, sim.TotalMass() * config.world.gravity, 1e-9);
  EXPECT_LT(s.force_residual_W.norm(), 1e-9);
  EXPECT_LT(s.torque_residual_B.norm(), 1e-9);
  EXPECT_EQ(s.aero_force_W.norm(), 0.0);
}

TEST(TrimTest, BalancesASteadyWind) {
  VehicleConfig config = DefaultConfig(0.2);
  config.world.initial_yaw = 0.7;
  for (const Eigen::Vector3d& wind :
       {Eigen::Vector3d(3.0, 0.0, 0.0), Eigen::Vector3d(2.0, -4.0, 0.5),
        Eigen::Vector3d(0.0, 6.0, 0.0)}) {
    const TrimSolution s = SolveTrim(config, wind, config.world.gravity);
    ASSERT_TRUE(s.converged) << wind.transpose();
    EXPECT_LT(s.force_residual_W.norm(), 1e-9);
    EXPECT_LT(s.torque_residual_B.norm(), 1e-9);
    EXPECT_NEAR(Yaw(s.q_WB), 0.7, 1e-12);  // yaw held
    // the packaged figures close the force balance: thrust + drag + weight = 0
    const Eigen::Vector3d z_B = s.q_WB * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d sum = s.thrust * z_B + s.aero_force_W -
                                s.total_mass * config.world.gravity * Eigen::Vector3d::UnitZ();
    EXPECT_LT(sum.norm(), 1e-9);
    // the drag pushes downwind, the thrust leans upwind
    EXPECT_GT(s.aero_force_W.head<2>().dot(wind.head<2>()), 0.0);
    EXPECT_LT(z_B.head<2>().dot(wind.head<2>()), 0.0);
    EXPECT_LE(s.iterations, 10);
    Measured("trim tilt at |wind| = " + std::to_string(wind.norm()) + " m/s",
             Tilt(s.q_WB) * 180.0 / M_PI, "deg");
  }
  // 3 m/s along x: drag about 2.3 N (the bench's steady flight in this wind: 2.30 N)
  const TrimSolution s3 = SolveTrim(config, {3.0, 0.0, 0.0}, config.world.gravity);
  EXPECT_NEAR(s3.aero_force_W.x(), 2.3, 0.3);
}

// The trim flown: the Bullet vehicle built at each wind's trim attitude, with the trim's
// rotor speeds held, hangs still for a second (open loop, nothing corrects it). The
// residuals above are the solver's own model; this is the plant's. An error dF in the
// trim's force balance accelerates the 1.6 kg vehicle by dF / m, a speed of dF / m after
// the second; an error dM in its moments turns it at dM / J (J about 0.02 kg m^2).
// Measured on this code: 0.7, 1.4 and 3.8 mm/s after 1 s and at most 1.0, 2.2 and 4.5
// mrad/s at 3, 4.5 and 6 m/s (what Bullet's contact-free step and the arm's joints leave).
// The bounds, 20 mm/s and 20 mrad/s, are 5 times the largest of these: a force error
// above 0.03 N (1.4 % of the 2.3 N drag at 3 m/s) or a moment error above 4e-4 N m fails.
// (A trim that takes each rod pair's drag for one rod's, 16 mN short at 3 m/s and 60 mN at
// 6 m/s, flies off at 45 to 205 mm/s and 27 to 143 mrad/s.)
TEST(TrimTest, TheTrimFliesStillForASecondInEveryWind) {
  VehicleConfig config = DefaultConfig(0.2);
  config.world.initial_yaw = 0.7;
  for (const Eigen::Vector3d& wind_W :
       {Eigen::Vector3d(3.0, 0.0, 0.0), Eigen::Vector3d(2.0, -4.0, 0.5),
        Eigen::Vector3d(0.0, 6.0, 0.0)}) {
    const TrimSolution s = SolveTrim(config, wind_W, config.world.gravity);
    ASSERT_TRUE(s.converged) << wind_W.transpose();
    wind::ConstantWind wind(wind_W);
    VehicleConfig c = config;
    c.world.initial_attitude = s.q_WB;
    AerialManipulator sim(c, &wind);
    sim.SetMotorSpeeds(s.motor_omega);
    double max_rate = 0.0;
    for (int k = 0; k < 1000; ++k) {  // 1 s
      sim.Step();
      max_rate = std::max(max_rate, sim.state().omega_B.norm());
    }
    const TruthState end = sim.state();
    const std::string at = " at wind " + std::to_string(wind_W.norm()) + " m/s";
    Measured("speed after 1 s flying the trim" + at, end.v_WB.norm(), "m/s");
    Measured("largest body rate over 1 s flying the trim" + at, max_rate, "rad/s");
    Measured("attitude change over 1 s flying the trim" + at, end.q_WB.angularDistance(s.q_WB),
             "rad");
    EXPECT_LT(end.v_WB.norm(), 0.02) << at;
    EXPECT_LT(max_rate, 0.02) << at;
  }
}

// An off-centre arm pose and payload in still air: the trim's unequal rotor speeds hold
// the Bullet vehicle still, equal speeds let it roll and pitch.
TEST(TrimTest, HoldsTheBulletVehicleWithAnOffCentreArm) {
  VehicleConfig config = DefaultConfig(0.3);
  config.arm.q_initial = Eigen::Vector3d(0.15, 0.6, 0.35);
  const TrimSolution s = SolveTrim(config, Eigen::Vector3d::Zero(), config.world.gravity);
  ASSERT_TRUE(s.converged);
  EXPECT_LT(Tilt(s.q_WB), 1e-12);  // still air: level, the rotors carry the moment
  EXPECT_GT((s.motor_omega.array() - s.motor_omega.mean()).abs().maxCoeff(), 1.0);

  auto fly = [&config](const Eigen::Vector4d& omega) {
    AerialManipulator sim(config, nullptr);
    sim.SetMotorSpeeds(omega);
    for (int k = 0; k < 200; ++k) sim.Step();  // 0.2 s, servos holding
    return sim.state();
  };
  const TruthState trimmed = fly(s.motor_omega);
  const TruthState equal = fly(Eigen::Vector4d::Constant(s.motor_omega.mean()));
  Measured("body rate after 0.2 s, trim speeds", trimmed.omega_B.norm(), "rad/s");
  Measured("body rate after 0.2 s, equal speeds", equal.omega_B.norm(), "rad/s");
  EXPECT_LT(trimmed.omega_B.norm(), 0.05 * equal.omega_B.norm());
  EXPECT_LT(trimmed.v_WB.norm(), 1e-3);
}

// The Bullet vehicle built at the trim's attitude (world.initial_attitude) with the trim's
// rotor speeds in that wind hangs still: no step from a level start.
TEST(TrimTest, TheBulletVehicleStartsStillAtTheTrimAttitudeInWind) {
  VehicleConfig config = DefaultConfig(0.2);
  config.world.initial_yaw = 0.4;
  const Eigen::Vector3d wind_W(3.0, 1.0, 0.0);
  const TrimSolution s = SolveTrim(config, wind_W, config.world.gravity);
  ASSERT_TRUE(s.converged);
  wind::ConstantWind wind(wind_W);
  auto fly = [&](bool trimmed) {
    VehicleConfig c = config;
    if (trimmed) c.world.initial_attitude = s.q_WB;
    AerialManipulator sim(c, &wind);
    EXPECT_LT(sim.state().q_WB.angularDistance(
                  trimmed ? s.q_WB
                          : Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()))),
              1e-12);
    sim.SetMotorSpeeds(s.motor_omega);
    for (int k = 0; k < 200; ++k) sim.Step();  // 0.2 s
    return sim.state();
  };
  const TruthState trimmed = fly(true);
  const TruthState level = fly(false);
  Measured("speed after 0.2 s from the trim attitude", trimmed.v_WB.norm(), "m/s");
  Measured("speed after 0.2 s from level", level.v_WB.norm(), "m/s");
  EXPECT_LT(trimmed.v_WB.norm(), 2e-3);
  EXPECT_LT(trimmed.omega_B.norm(), 0.02);
  EXPECT_GT(level.v_WB.norm(), 20.0 * trimmed.v_WB.norm());
}

TEST(TrimTest, RejectsBadInput) {
  const VehicleConfig config = DefaultConfig(0.2);
  EXPECT_THROW((void)SolveTrim(config, Eigen::Vector3d(NAN, 0, 0), 9.81), std::invalid_argument);
  EXPECT_THROW((void)SolveTrim(config, Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::physics
