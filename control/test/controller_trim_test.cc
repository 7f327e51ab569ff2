// Controller::Trim: every built-in controller started at a steady flight condition returns,
// on its first Update there, the trim's thrust and attitude (no transient); the inner loop
// started there returns the trim's rotor speeds.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "control/attitude_control.h"
#include "control/controller_factory.h"
#include "control/inner_loop.h"
#include "control/test/raw_estimate.h"

namespace deltabench::control {
namespace {

// A vehicle leaning into a wind: roll, pitch and yaw (ZYX, yaw = the reference yaw), rotor
// speeds that give a thrust above m_B g (an unknown payload) with a small roll/pitch
// differential (the moment of a drag below the rotors).
struct Scene {
  TrimPoint trim;
  Observation observation;
};

Scene SteadyScene(const VehicleModel& vehicle) {
  Scene s;
  TrimPoint& t = s.trim;
  const double yaw = 0.4;
  t.q_WB = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX());
  const double thrust = 1.25 * vehicle.mass * vehicle.gravity / std::cos(0.16);
  const double omega = std::sqrt(thrust / (4.0 * vehicle.k_f));
  t.motor_omega = Eigen::Vector4d(omega + 3.0, omega - 2.0, omega - 3.0, omega + 2.0);
  t.thrust = vehicle.k_f * t.motor_omega.squaredNorm();
  t.p_WB = {0.2, -0.1, 1.5};
  t.servo_q = Eigen::Vector3d::Constant(0.35);
  t.reference.p_WB = t.p_WB;
  t.reference.yaw = yaw;
  t.reference.p_E = {0.0, 0.0, -0.117};
  // what the sensors read there: at rest, the accelerometer sees R^T g z_W
  Observation& o = s.observation;
  o.t = 0.0;
  o.mocap_stamp = o.imu_stamp = o.servo_stamp = 0.0;
  o.p_WB = t.p_WB;
  o.q_WB = t.q_WB;
  o.specific_force_B = t.q_WB.conjugate() * Eigen::Vector3d(0.0, 0.0, vehicle.gravity);
  o.servo_q = t.servo_q;
  o.motor_command = t.motor_omega;
  return s;
}

class TrimEveryControllerTest : public testing::TestWithParam<std::string> {};

TEST_P(TrimEveryControllerTest, FirstUpdateAtTheTrimGivesItsThrustAndAttitude) {
  ControllerConfig config;
  config.vehicle.payload_mass = 0.2;
  const Scene scene = SteadyScene(config.vehicle);
  const std::unique_ptr<Controller> c = MakeController(GetParam(), config);
  ASSERT_TRUE(c->Trim(scene.trim));
  const Command cmd = c->Update(control::test::WithRawEstimate(scene.observation), scene.trim.reference);
  EXPECT_NEAR(cmd.thrust, scene.trim.thrust, 1e-9 * scene.trim.thrust);
  EXPECT_LT(cmd.body_rates.norm(), 1e-9);  // the attitude is the setpoint already
  // and it stays there: a few more steps at the same point
  Observation o = scene.observation;
  for (int k = 1; k <= 20; ++k) {
    o.t = o.mocap_stamp = o.imu_stamp = o.servo_stamp = 0.01 * k;
    const Command next = c->Update(control::test::WithRawEstimate(o), scene.trim.reference);
    EXPECT_NEAR(next.thrust, scene.trim.thrust, 1e-6 * scene.trim.thrust) << k;
    EXPECT_LT(next.body_rates.norm(), 1e-6) << k;
  }
  // cold, the same first step is a transient
  const std::unique_ptr<Controller> cold = MakeController(GetParam(), config);
  const Command first = cold->Update(scene.observation, scene.trim.reference);
  EXPECT_GT(std::abs(first.thrust - scene.trim.thrust) + first.body_rates.norm(), 0.1);
}

INSTANTIATE_TEST_SUITE_P(BuiltIns, TrimEveryControllerTest, testing::ValuesIn(ControllerNames()),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(TrimTest, Px4WithoutTheEstimatorKeepsItsHoverThrustAndTheVerticalIntegratorHoldsTheRest) {
  ControllerConfig config;
  config.px4.hover_thrust_estimator = false;
  const Scene scene = SteadyScene(config.vehicle);
  Px4Controller c(config.px4, config.arm, config.vehicle);
  ASSERT_TRUE(c.Trim(scene.trim));
  EXPECT_NEAR(c.hover_thrust(), config.vehicle.mass * config.vehicle.gravity /
                                    config.vehicle.MaxCollectiveThrust(), 1e-12);
  EXPECT_GT(c.velocity_integral().z(), 1.0);  // 25 % more than m_B g
  const Command cmd = c.Update(control::test::WithRawEstimate(scene.observation), scene.trim.reference);
  EXPECT_NEAR(cmd.thrust, scene.trim.thrust, 1e-9 * scene.trim.thrust);
  EXPECT_LT(cmd.body_rates.norm(), 1e-9);
}

TEST(TrimTest, InnerLoopStartsAtTheTrimRotorSpeeds) {
  const ControllerConfig config;
  const Scene scene = SteadyScene(config.vehicle);
  InnerLoop inner(config.rate, config.mixer, config.vehicle);
  Command cmd;
  cmd.thrust = scene.trim.thrust;
  cmd.torque_ff = Eigen::Vector3d(0.01, -0.02, 0.0);  // part of the torque fed forward
  inner.Trim(scene.trim, cmd.torque_ff);
  const MixerResult& mix = inner.Update(cmd, Eigen::Vector3d::Zero(), 1.0 / config.rate.rate);
  EXPECT_LT((mix.omega - scene.trim.motor_omega).norm(), 1e-6);
  // cold, the differential is lost
  InnerLoop cold(config.rate, config.mixer, config.vehicle);
  const MixerResult& mix_cold = cold.Update(cmd, Eigen::Vector3d::Zero(), 1.0 / config.rate.rate);
  EXPECT_GT((mix_cold.omega - scene.trim.motor_omega).norm(), 1.0);
}

}  // namespace
}  // namespace deltabench::control
