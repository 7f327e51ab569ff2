#pragma once

// Open-loop controller inputs near the hover point, shared by the controller tests
// (control/test/ and tests/controllers_test.cc): a recorded sequence, flying it, and a
// bit-for-bit comparison of the commands.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <vector>

#include "control/controller.h"
#include "control/test/raw_estimate.h"

namespace deltabench::control::test {

/// One call of Controller::Update.
struct Step {
  Observation observation;
  Reference reference;
};

/// The arm's joints in RecordedInputs: q = rest + amplitude sin(omega t).
struct ServoMotion {
  Eigen::Vector3d rest;       ///< rad
  Eigen::Vector3d amplitude;  ///< rad
  double omega{1.0};          ///< rad/s
};

/// 3 s of sensor readings at 100 Hz near the hover point at 1 m height: position offsets
/// of a few cm, velocities of a few cm/s, a tilt of up to 0.03 rad, small body rates, a
/// specific force near 1 g, the pose one tick old; motors near hover_omega [rad/s] (+-10
/// rad/s); the arm moving as `servo` says. The reference holds the base at (0, 0, 1) m and
/// the end-effector at (0, 0, -0.117) m.
inline std::vector<Step> RecordedInputs(double hover_omega, const ServoMotion& servo) {
  std::vector<Step> steps;
  for (int k = 0; k < 300; ++k) {
    const double t = 0.01 * k;
    Step s;
    Observation& o = s.observation;
    o.t = t;
    o.mocap_stamp = t - 0.01;
    o.p_WB = {0.05 * std::sin(t), -0.03 * std::cos(2.0 * t), 1.0 + 0.02 * std::sin(3.0 * t)};
    o.v_WB = {0.05 * std::cos(t), 0.06 * std::sin(2.0 * t), 0.06 * std::cos(3.0 * t)};
    o.q_WB = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.03 * std::sin(1.5 * t), Eigen::Vector3d(1.0, 0.5, 0.1).normalized()));
    o.imu_stamp = t;
    o.specific_force_B = {0.2 * std::sin(t), -0.1 * std::cos(t), 9.81 + 0.3 * std::sin(2.0 * t)};
    o.omega_B = {0.02 * std::cos(1.5 * t), -0.01 * std::sin(t), 0.005};
    o.servo_stamp = t;
    o.servo_q = servo.rest + servo.amplitude * std::sin(servo.omega * t);
    o.servo_q_dot = servo.amplitude * servo.omega * std::cos(servo.omega * t);
    o.motor_command = Eigen::Vector4d::Constant(hover_omega) +
                      Eigen::Vector4d(1.0, -1.0, 2.0, -2.0) * 5.0 * std::sin(t);
    s.reference.p_WB = {0.0, 0.0, 1.0};
    s.reference.p_E = {0.0, 0.0, -0.117};
    steps.push_back(s);
  }
  return steps;
}

/// The commands of `controller` over the first `n` steps (0: all of them).
inline std::vector<Command> Fly(Controller* controller, const std::vector<Step>& steps,
                                std::size_t n = 0) {
  std::vector<Command> out;
  const std::size_t count = n == 0 ? steps.size() : n;
  for (std::size_t k = 0; k < count; ++k) {
    out.push_back(controller->Update(WithRawEstimate(steps[k].observation), steps[k].reference));
  }
  return out;
}

/// Asserts that two command sequences are equal bit for bit.
inline void ExpectSame(const std::vector<Command>& a, const std::vector<Command>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].thrust, b[k].thrust) << "step " << k;
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(a[k].body_rates(i), b[k].body_rates(i)) << "step " << k;
      ASSERT_EQ(a[k].torque_ff(i), b[k].torque_ff(i)) << "step " << k;
      ASSERT_EQ(a[k].servo_velocity(i), b[k].servo_velocity(i)) << "step " << k;
    }
  }
}

}  // namespace deltabench::control::test
