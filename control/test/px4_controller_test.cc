#include "control/px4_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include "control/controller_factory.h"
#include "control/mixer.h"
#include "control/rate_controller.h"
#include "control/test/raw_estimate.h"

namespace deltabench::control {
namespace {

constexpr double kPhysicsDt = 0.001;  // 1 kHz
constexpr int kRateEvery = 2;         // rate loop at 500 Hz
constexpr int kControlEvery = 4;      // controller at 250 Hz (outer loop 100 Hz inside)

// An ideal rigid-body quadrotor: instantaneous motors through the mixer, no drag.
//   m v̇ = T R e_z − m g e_z + f_ext,   J ω̇ = τ − ω × J ω
class IdealQuad {
 public:
  explicit IdealQuad(const ControllerConfig& config, const Px4Config& px4)
      : config_(config),
        controller_(px4, config.arm, config.vehicle, config.outer_loop_rate),
        rate_(config.rate, config.vehicle),
        mixer_(config.vehicle, config.mixer) {}

  Eigen::Vector3d p{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d omega{Eigen::Vector3d::Zero()};
  Eigen::Vector3d f_ext{Eigen::Vector3d::Zero()};
  double mass{0.0};  // kg, true mass; 0: the controller's belief m_B
  Reference reference;
  std::vector<Command> commands;  // every controller output, for replay checks
  bool finite{true};

  Px4Controller& controller() { return controller_; }

  /// Vehicle, clock and the shared loops back to the start (the controller is untouched).
  void Restart() {
    p.setZero();
    v.setZero();
    q.setIdentity();
    omega.setZero();
    f_ext.setZero();
    reference = Reference{};
    commands.clear();
    finite = true;
    rate_.Reset();
    command_ = Command{};
    mix_ = MixerResult{};
    acc_.setZero();
    k_ = 0;
  }

  /// Runs for `duration` s, calling `probe(t)` after every physics step.
  void Run(double duration, const std::function<void(double)>& probe) {
    const int steps = static_cast<int>(std::lround(duration / kPhysicsDt));
    const VehicleModel& vm = config_.vehicle;
    const double m = mass > 0.0 ? mass : vm.mass;
    for (int i = 0; i < steps; ++i, ++k_) {
      const double t = k_ * kPhysicsDt;
      if (k_ % kControlEvery == 0) {
        Observation obs;
        obs.t = t;
        obs.mocap_stamp = obs.imu_stamp = obs.servo_stamp = t;
        obs.p_WB = p;
        obs.q_WB = q;
        obs.v_WB = v;
        obs.omega_B = omega;
        obs.specific_force_B = q.conjugate() * (acc_ + vm.gravity * Eigen::Vector3d::UnitZ());
        obs.servo_q = Eigen::Vector3d::Constant(0.35);
        obs.motor_command = mix_.omega;
        command_ = controller_.Update(control::test::WithRawEstimate(obs), reference);
        commands.push_back(command_);
        finite = finite && std::isfinite(command_.thrust) && command_.body_rates.allFinite() &&
                 command_.servo_velocity.allFinite();
      }
      if (k_ % kRateEvery == 0) {
        const Eigen::Vector3d torque =
            rate_.Update(command_.body_rates, omega, kRateEvery * kPhysicsDt, command_.torque_ff);
        mix_ = mixer_.Mix(command_.thrust, torque);
        rate_.SetSaturation(mix_.saturation);
      }
      // semi-implicit Euler
      acc_ = (q * Eigen::Vector3d(0.0, 0.0, mix_.thrust) + f_ext) / m -
             vm.gravity * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d J = vm.inertia_diag;
      const Eigen::Vector3d omega_dot =
          (mix_.torque - omega.cross(J.cwiseProduct(omega))).cwiseQuotient(J);
      v += acc_ * kPhysicsDt;
      p += v * kPhysicsDt;
      omega += omega_dot * kPhysicsDt;
      const Eigen::Vector3d rot = omega * kPhysicsDt;
      const double angle = rot.norm();
      if (angle > 0.0) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, rot / angle));
      q.normalize();
      finite = finite && p.allFinite() && v.allFinite() && omega.allFinite();
      probe(t + kPhysicsDt);
    }
  }

  [[nodiscard]] double Tilt() const {
    return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
  }

 private:
  ControllerConfig config_;
  Px4Controller controller_;
  RateController rate_;
  Mixer mixer_;
  Command command_;
  MixerResult mix_;
  Eigen::Vector3d acc_{Eigen::Vector3d::Zero()};
  int k_{0};
};

double Yaw(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

double Tilt(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

struct Inputs {
  Observation obs;
  Reference ref;
};

// At rest at the hover point, (0, 0, 1) m, the arm at 0.35 rad on each joint, t = 0; the
// reference holds that position.
Inputs AtHover() {
  Inputs in;
  in.obs.p_WB = Eigen::Vector3d(0.0, 0.0, 1.0);
  in.obs.servo_q = Eigen::Vector3d::Constant(0.35);
  in.ref.p_WB = in.obs.p_WB;
  return in;
}

TEST(Px4ControllerTest, ConvergesFromOffset) {
  const ControllerConfig config;
  IdealQuad quad(config, config.px4);
  quad.p = Eigen::Vector3d(0.3, 0.0, 1.0);
  quad.reference.p_WB = Eigen::Vector3d(0.0, 0.0, 1.0);
  quad.reference.yaw = 0.5;
  double max_tilt = 0.0;
  double late_error = 0.0;
  double error_at_1s = 0.0;
  // PX4's velocity integrator leaves a slow real mode (~0.21 1/s with these gains): the
  // last millimetres take ~15 s
  quad.Run(20.0, [&](double t) {
    max_tilt = std::max(max_tilt, quad.Tilt());
    const double e = (quad.p - quad.reference.p_WB).norm();
    if (std::abs(t - 1.0) < 1e-9) error_at_1s = e;
    if (t > 15.0) late_error = std::max(late_error, e);
  });
  ASSERT_TRUE(quad.finite);
  EXPECT_GT(error_at_1s, 0.1);
  EXPECT_LT(late_error, 2e-3);
  EXPECT_LT(std::abs(Yaw(quad.q) - 0.5), 1e-3);
  EXPECT_LT(max_tilt, config.px4.tilt_max);
  RecordProperty("late_error_m", std::to_string(late_error));
  RecordProperty("max_tilt_deg", std::to_string(max_tilt * 180.0 / M_PI));
}

TEST(Px4ControllerTest, TiltNeverExceedsLimitOnFarStep) {
  ControllerConfig config;
  Px4Config px4 = config.px4;
  px4.xy_vel_max = 50.0;  // let the acceleration demand saturate the tilt
  px4.xy_acc_max = 0.0;
  IdealQuad quad(config, px4);
  quad.p = Eigen::Vector3d(0.0, 0.0, 1.0);
  quad.reference.p_WB = Eigen::Vector3d(30.0, 10.0, 1.0);
  double max_tilt = 0.0;
  double max_tilt_sp = 0.0;
  double min_z = 1.0;
  quad.Run(4.0, [&](double) {
    max_tilt = std::max(max_tilt, quad.Tilt());
    max_tilt_sp = std::max(max_tilt_sp, Tilt(quad.controller().attitude_setpoint()));
    min_z = std::min(min_z, quad.p.z());
  });
  ASSERT_TRUE(quad.finite);
  const double limit = px4.tilt_max;
  EXPECT_LE(max_tilt_sp, limit + 1e-9);
  EXPECT_GT(max_tilt_sp, limit - 1e-3);  // the limit was active
  // the vehicle follows the setpoint through the attitude and rate loops: a small overshoot
  EXPECT_LT(max_tilt, limit + 2.5 * M_PI / 180.0);
  EXPECT_GT(min_z, 1.0 - 0.15);  // altitude priority: at most 15 cm lost on a 45° step
  RecordProperty("max_tilt_deg", std::to_string(max_tilt * 180.0 / M_PI));
  RecordProperty("min_z_m", std::to_string(min_z));
}

TEST(Px4ControllerTest, FarStepRespectsVelocityLimit) {
  ControllerConfig config;
  Px4Config px4 = config.px4;
  px4.xy_vel_max = 2.0;
  IdealQuad quad(config, px4);
  quad.p = Eigen::Vector3d(0.0, 0.0, 1.0);
  quad.reference.p_WB = Eigen::Vector3d(-8.0, 6.0, 3.0);
  double max_speed_xy = 0.0;
  double max_speed_sp = 0.0;
  double max_climb = 0.0;
  quad.Run(12.0, [&](double) {
    max_speed_xy = std::max(max_speed_xy, quad.v.head<2>().norm());
    max_speed_sp = std::max(max_speed_sp, quad.controller().velocity_setpoint_W().head<2>().norm());
    max_climb = std::max(max_climb, quad.v.z());
  });
  ASSERT_TRUE(quad.finite);
  EXPECT_LE(max_speed_sp, 2.0 + 1e-12);
  EXPECT_LT(max_speed_xy, 2.0 * 1.12);  // PI velocity loop: a small overshoot
  EXPECT_GT(max_speed_xy, 2.0 * 0.95);
  EXPECT_LT(max_climb, px4.z_vel_max_up * 1.05);
  EXPECT_LT((quad.p - quad.reference.p_WB).norm(), 0.05);
  RecordProperty("max_speed_xy", std::to_string(max_speed_xy));
  RecordProperty("max_climb", std::to_string(max_climb));
}

// PX4 without its hover-thrust estimator (MPC_USE_HTE = 0): the integrators take a constant
// force, the vertical one holding the difference to the hover thrust.
TEST(Px4ControllerTest, VelocityIntegratorRemovesConstantForce) {
  const ControllerConfig config;
  Px4Config px4 = config.px4;
  px4.hover_thrust_estimator = false;
  IdealQuad quad(config, px4);
  quad.p = Eigen::Vector3d(0.0, 0.0, 1.0);
  quad.reference.p_WB = quad.p;
  quad.f_ext = Eigen::Vector3d(0.8, -0.5, -1.0);  // N
  double peak_error = 0.0;
  double late_error = 0.0;
  quad.Run(40.0, [&](double t) {
    const double e = (quad.p - quad.reference.p_WB).norm();
    peak_error = std::max(peak_error, e);
    if (t > 35.0) late_error = std::max(late_error, e);
  });
  ASSERT_TRUE(quad.finite);
  EXPECT_GT(peak_error, 0.05);
  EXPECT_LT(late_error, 2e-3);
  // PX4 tilts from (a_x, a_y, g) and keeps the vertical thrust, so the horizontal
  // integrator settles at -f_xy g / (m g - f_z), the vertical one at -f_z / m
  const double m = config.vehicle.mass;
  const double g = config.vehicle.gravity;
  Eigen::Vector3d expected = -quad.f_ext / m;
  expected.head<2>() = -quad.f_ext.head<2>() * g / (m * g - quad.f_ext.z());
  EXPECT_LT((quad.controller().velocity_integral() - expected).norm(), 1e-3 * expected.norm());
  EXPECT_EQ(quad.controller().hover_thrust(), m * g / config.vehicle.MaxCollectiveThrust());
  RecordProperty("late_error_m", std::to_string(late_error));
  RecordProperty("peak_error_m", std::to_string(peak_error));
}

// With the estimator (PX4's default) the hover thrust takes the vertical force over from the
// vertical integrator, which returns to zero.
TEST(Px4ControllerTest, HoverThrustEstimatorAbsorbsTheVerticalIntegrator) {
  const ControllerConfig config;
  IdealQuad quad(config, config.px4);
  quad.p = Eigen::Vector3d(0.0, 0.0, 1.0);
  quad.reference.p_WB = quad.p;
  quad.f_ext = Eigen::Vector3d(0.8, -0.5, -1.0);  // N
  double late_error = 0.0;
  quad.Run(60.0, [&](double t) {
    if (t > 50.0) late_error = std::max(late_error, (quad.p - quad.reference.p_WB).norm());
  });
  ASSERT_TRUE(quad.finite);
  const double m = config.vehicle.mass;
  const double g = config.vehicle.gravity;
  const double h_true = (m * g - quad.f_ext.z()) / config.vehicle.MaxCollectiveThrust();
  std::cout << "measured: hover thrust " << quad.controller().hover_thrust() << " (true " << h_true
            << "), vertical integrator " << quad.controller().velocity_integral().z()
            << " m/s^2, late error " << late_error * 1e3 << " mm\n";
  EXPECT_TRUE(quad.controller().hover_thrust_estimator().valid());
  EXPECT_NEAR(quad.controller().hover_thrust(), h_true, 1e-3 * h_true);
  EXPECT_LT(std::abs(quad.controller().velocity_integral().z()), 0.02);
  EXPECT_LT(late_error, 1e-3);
}

// An unknown payload (the truth 1.782 kg, the belief m_B = 1.382 kg, as model.md §3): the
// hover-thrust estimate converges to the true hover thrust.
TEST(Px4ControllerTest, HoverThrustEstimatorConvergesToTheTrueHoverThrust) {
  const ControllerConfig config;
  IdealQuad quad(config, config.px4);
  quad.mass = config.vehicle.mass + 0.4;
  quad.p = Eigen::Vector3d(0.0, 0.0, 1.0);
  quad.reference.p_WB = quad.p;
  const double h_true = quad.mass * config.vehicle.gravity / config.vehicle.MaxCollectiveThrust();
  EXPECT_NEAR(quad.controller().hover_thrust(), 0.5002, 1e-4);  // m_B g / T_max
  double at_5s = 0.0;
  double min_z = 1.0;
  quad.Run(30.0, [&](double t) {
    if (std::abs(t - 5.0) < 1e-9) at_5s = quad.controller().hover_thrust();
    min_z = std::min(min_z, quad.p.z());
  });
  ASSERT_TRUE(quad.finite);
  std::cout << "measured: hover thrust at 5 s " << at_5s << ", at 30 s "
            << quad.controller().hover_thrust() << ", true " << h_true << "; sag "
            << (1.0 - min_z) * 1e3 << " mm\n";
  EXPECT_NEAR(at_5s, h_true, 0.01);
  EXPECT_NEAR(quad.controller().hover_thrust(), h_true, 1e-3);
  EXPECT_LT(std::abs(quad.controller().velocity_integral().z()), 0.05);
  EXPECT_LT(std::abs(quad.p.z() - 1.0), 1e-3);
}

// A constant horizontal force with a vertical part (rotor drag in a 3 m/s wind: 2.3 N
// downwind, 0.35 N up): no steady position error with the estimator. Without it the
// vertical integrator keeps a_z = -f_z / m < 0, the produced horizontal acceleration is
// a_xy (1 + a_z / g) < a_xy, and the anti-windup biases the velocity error by
// (2 / K_vp) (|a_z| / g) |a_xy|: a steady error of that over K_p (51 mm here).
TEST(Px4ControllerTest, NoSteadyErrorInAConstantHorizontalDisturbance) {
  const ControllerConfig config;
  const Eigen::Vector3d f_ext(2.3, 0.0, 0.35);
  const double m = config.vehicle.mass;
  const double g = config.vehicle.gravity;
  auto steady_error = [&](bool hte) {
    Px4Config px4 = config.px4;
    px4.hover_thrust_estimator = hte;
    IdealQuad quad(config, px4);
    quad.p = Eigen::Vector3d(0.0, 0.0, 1.0);
    quad.reference.p_WB = quad.p;
    quad.f_ext = f_ext;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    quad.Run(60.0, [&](double t) {
      if (t > 50.0) {
        sum += quad.p - quad.reference.p_WB;
        ++n;
      }
    });
    EXPECT_TRUE(quad.finite);
    return Eigen::Vector3d(sum / n);
  };
  const Eigen::Vector3d with = steady_error(true);
  const Eigen::Vector3d without = steady_error(false);
  const double a_z = -f_ext.z() / m;
  const double a_xy = f_ext.x() * g / (m * g - f_ext.z());
  const double bias =
      (2.0 / config.px4.xy_vel_p) * (-a_z / g) * a_xy / config.px4.xy_p;  // m, downwind
  std::cout << "measured: steady error with the estimator " << with.transpose() * 1e3
            << " mm, without " << without.transpose() * 1e3 << " mm (predicted " << bias * 1e3
            << " mm)\n";
  EXPECT_LT(with.norm(), 1e-4);
  EXPECT_NEAR(without.x(), bias, 0.02 * bias);
}

TEST(Px4ControllerTest, ResetRestoresIdenticalOutputs) {
  const ControllerConfig config;
  auto fly = [](IdealQuad& quad) {
    quad.Restart();
    quad.p = Eigen::Vector3d(0.2, -0.1, 0.9);
    quad.reference.p_WB = Eigen::Vector3d(0.0, 0.0, 1.0);
    quad.reference.yaw = -0.3;
    quad.reference.yaw_rate = 0.1;
    quad.f_ext = Eigen::Vector3d(0.3, 0.0, 0.0);
    quad.Run(2.0, [](double) {});
  };
  // closed loop: a used-then-reset controller flies exactly the first flight again
  IdealQuad quad(config, config.px4);
  fly(quad);
  const std::vector<Command> first = quad.commands;
  ASSERT_EQ(first.size(), 500u);
  ASSERT_TRUE(quad.finite);
  quad.controller().Reset();
  EXPECT_EQ(quad.controller().velocity_integral().norm(), 0.0);
  fly(quad);
  ASSERT_EQ(quad.commands.size(), first.size());
  for (size_t i = 0; i < first.size(); ++i) {
    ASSERT_EQ(quad.commands[i].thrust, first[i].thrust) << i;
    ASSERT_EQ(quad.commands[i].body_rates, first[i].body_rates) << i;
    ASSERT_EQ(quad.commands[i].servo_velocity, first[i].servo_velocity) << i;
  }

  // open loop: a fresh and a reset controller agree bit for bit on the same inputs
  Px4Controller fresh(config.px4, config.arm, config.vehicle);
  Px4Controller& reset = quad.controller();
  reset.Reset();
  Observation obs;
  obs.servo_q = Eigen::Vector3d::Constant(0.35);
  Reference ref;
  ref.p_WB = Eigen::Vector3d(0.5, -0.2, 1.5);
  ref.yaw = 0.7;
  int compared = 0;
  for (int k = 0; k < 300; ++k) {
    obs.t = 0.004 * k;
    obs.p_WB = Eigen::Vector3d(0.001 * k, -0.0005 * k, 1.0 + 0.0002 * k);
    obs.v_WB = Eigen::Vector3d(0.25, -0.125, 0.05);
    obs.q_WB = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.001 * k, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()));
    obs.omega_B = Eigen::Vector3d(0.01, -0.02, 0.03) * std::sin(0.1 * k);
    obs.specific_force_B = Eigen::Vector3d(0.1, 0.0, 9.81);
    const Command a = fresh.Update(control::test::WithRawEstimate(obs), ref);
    const Command b = reset.Update(control::test::WithRawEstimate(obs), ref);
    ASSERT_TRUE(std::isfinite(a.thrust) && a.body_rates.allFinite());
    ASSERT_EQ(a.thrust, b.thrust);
    ASSERT_EQ(a.body_rates, b.body_rates);
    ASSERT_EQ(a.servo_velocity, b.servo_velocity);
    ++compared;
  }
  EXPECT_EQ(compared, 300);
}

TEST(Px4ControllerTest, HoverThrustMatchesBelievedWeight) {
  const ControllerConfig config;
  Px4Controller controller(config.px4, config.arm, config.vehicle);
  auto [obs, ref] = AtHover();
  const Command c = controller.Update(control::test::WithRawEstimate(obs), ref);
  EXPECT_NEAR(c.thrust, config.vehicle.mass * config.vehicle.gravity, 1e-12);
  EXPECT_NEAR(c.body_rates.norm(), 0.0, 1e-12);
  // a position error east (+x_W) tilts toward +x: positive pitch rate in FLU
  ref.p_WB.x() += 0.5;
  obs.t = 0.01;
  const Command d = controller.Update(control::test::WithRawEstimate(obs), ref);
  EXPECT_GT(d.body_rates.y(), 0.1);
  EXPECT_NEAR(d.body_rates.x(), 0.0, 1e-9);
  // the payload belief is not PX4's: its thrust law is the vehicle's m_B (model.md §3)
  ControllerConfig with_payload = config;
  with_payload.vehicle.payload_mass = 0.4;
  Px4Controller loaded(with_payload.px4, with_payload.arm, with_payload.vehicle);
  obs.t = 0.0;
  ref.p_WB = obs.p_WB;
  EXPECT_NEAR(loaded.Update(control::test::WithRawEstimate(obs), ref).thrust,
              config.vehicle.mass * config.vehicle.gravity, 1e-12);
}

// Told of a payload change, px4 moves its hover thrust by the mass change: the thrust steps
// by Δm g at once (the integrators keep their state).
TEST(Px4ControllerTest, PayloadBeliefUpdateStepsTheHoverThrust) {
  const ControllerConfig config;
  Px4Controller controller(config.px4, config.arm, config.vehicle);
  auto [obs, ref] = AtHover();
  const double before = controller.Update(control::test::WithRawEstimate(obs), ref).thrust;
  ASSERT_TRUE(controller.SetPayloadBelief(0.3));
  obs.t = 0.01;
  const double after = controller.Update(control::test::WithRawEstimate(obs), ref).thrust;
  EXPECT_NEAR(after - before, 0.3 * config.vehicle.gravity, 1e-9);
  // PX4's hover thrust is the collective it commands at a zero acceleration setpoint
  // (PositionControl::_accelerationControl, PX4-Autopilot src/modules/mc_pos_control/
  // PositionControl/PositionControl.cpp at 0e548f07: collective = a_z h / g - h, NED, so
  // |thrust| = h at a_z = 0): on the reference, at rest, the command over the largest
  // thrust is hover_thrust(), and that thrust carries the believed weight (m + 0.3) g
  EXPECT_NEAR(after / config.vehicle.MaxCollectiveThrust(), controller.hover_thrust(), 1e-12);
  EXPECT_NEAR(after, (config.vehicle.mass + 0.3) * config.vehicle.gravity, 1e-9);
}

// The body rates against PX4's attitude law (PX4-Autopilot src/modules/mc_att_control/
// AttitudeControl/AttitudeControl.cpp at 01486656, AttitudeControl::update and
// setProportionalGain): rate = P .* 2 vec(q_e), q_e canonical, from the current to the
// desired attitude; the yaw error is first scaled by MC_YAW_WEIGHT w (the yaw angle of
// the desired attitude relative to the reduced one becomes w psi) and the yaw gain is
// MC_YAW_P / w. So at rest on the reference (a vertical thrust setpoint, yaw 0):
//   rolled by theta:   rate_x = -MC_ROLL_P 2 sin(theta / 2), rate_y = rate_z = 0
//   pitched by theta:  rate_y = -MC_PITCH_P 2 sin(theta / 2)
//   yawed by -psi:     rate_z = (MC_YAW_P / w) 2 sin(w psi / 2), no tilt rates
// (within the rate limits MC_ROLLRATE_MAX ...: 220 deg/s, not reached here).
TEST(Px4ControllerTest, BodyRatesFollowPx4sAttitudeLaw) {
  const ControllerConfig config;
  const Px4Config& px4 = config.px4;
  const auto rates = [&](const Eigen::Quaterniond& q) {
    Px4Controller controller(px4, config.arm, config.vehicle);
    auto [obs, ref] = AtHover();
    obs.q_WB = q;
    // at rest: the IMU reads +g up, in the tilted body (no acceleration for the D term)
    obs.specific_force_B = q.conjugate() * Eigen::Vector3d(0.0, 0.0, config.vehicle.gravity);
    const Command c = controller.Update(control::test::WithRawEstimate(obs), ref);
    // the attitude setpoint is level at yaw 0: the thrust vector is vertical
    EXPECT_LT(controller.attitude_setpoint().angularDistance(Eigen::Quaterniond::Identity()),
              1e-12);
    return c.body_rates;
  };
  const double theta = 0.1;
  const Eigen::Vector3d roll =
      rates(Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX())));
  EXPECT_NEAR(roll.x(), -px4.roll_p * 2.0 * std::sin(theta / 2.0), 1e-9);
  EXPECT_NEAR(roll.y(), 0.0, 1e-9);
  EXPECT_NEAR(roll.z(), 0.0, 1e-9);
  const Eigen::Vector3d pitch =
      rates(Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY())));
  EXPECT_NEAR(pitch.y(), -px4.pitch_p * 2.0 * std::sin(theta / 2.0), 1e-9);
  EXPECT_NEAR(pitch.x(), 0.0, 1e-9);
  const double psi = 0.5;
  const double w = px4.yaw_weight;
  const Eigen::Vector3d yaw =
      rates(Eigen::Quaterniond(Eigen::AngleAxisd(-psi, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR(yaw.z(), px4.yaw_p / w * 2.0 * std::sin(w * psi / 2.0), 1e-9);
  EXPECT_NEAR(yaw.x(), 0.0, 1e-9);
  EXPECT_NEAR(yaw.y(), 0.0, 1e-9);
}

TEST(Px4ControllerTest, FactoryBuildsPx4AndRejectsUnknownNames) {
  const ControllerConfig config;
  const auto controller = MakeController("px4", config);
  ASSERT_NE(controller, nullptr);
  EXPECT_EQ(controller->name(), "px4");
  EXPECT_EQ(ControllerNames(), (std::vector<std::string>{"px4", "ndob", "ndob_hpf", "eso",
                                                         "reference_outer", "ndob_hpf_plus"}));
  for (const std::string& name : ControllerNames())
    EXPECT_EQ(MakeController(name, config)->name(), name);
  try {
    (void)MakeController("lqr", config);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("px4"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("lqr"), std::string::npos);
  }
  ControllerConfig bad = config;
  bad.rate.rate = 50.0;  // below the rate loop's 100 Hz floor
  EXPECT_THROW((void)MakeController("px4", bad), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::control

namespace deltabench::control {
namespace {

TEST(OuterLoopSchedule, RunsEveryPeriodOnTheControllersClockAndRestartsWhenItGoesBack) {
  OuterLoopSchedule schedule(0.01);
  ASSERT_TRUE(schedule.Due(0.5).has_value());  // the first call starts the schedule
  EXPECT_FALSE(schedule.Due(0.505).has_value());
  EXPECT_NEAR(schedule.Due(0.51).value_or(-1.0), 0.01, 1e-12);
  // called at 1 kHz: due once per 10 ms, with dt the time since the last step
  int steps = 0;
  for (int k = 1; k <= 100; ++k) {
    const std::optional<double> dt = schedule.Due(0.51 + 0.001 * k);
    if (dt) {
      ++steps;
      EXPECT_NEAR(*dt, 0.01, 1e-9);
    }
  }
  EXPECT_EQ(steps, 10);
  EXPECT_FALSE(schedule.Due(0.6105).has_value());
  // a gap is capped at 5 periods; a clock that went back restarts with one period
  EXPECT_NEAR(*schedule.Due(1.0), 0.05, 1e-12);
  EXPECT_NEAR(*schedule.Due(0.2), 0.01, 1e-12);
  schedule.Reset();
  EXPECT_NEAR(*schedule.Due(0.3), 0.01, 1e-12);
}

}  // namespace
}  // namespace deltabench::control
