#include "physics/config_validation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace deltabench::physics {
namespace {

[[noreturn]] void Fail(const std::string& field, double value, const std::string& expected) {
  std::ostringstream os;
  os << field << " = " << value << " is invalid (expected " << expected
     << ")";
  throw std::invalid_argument(os.str());
}

void Positive(const std::string& field, double value, const std::string& unit) {
  if (!(value > 0.0) || !std::isfinite(value)) Fail(field, value, "> 0 " + unit);
}

void NonNegative(const std::string& field, double value, const std::string& unit) {
  if (!(value >= 0.0) || !std::isfinite(value)) Fail(field, value, ">= 0 " + unit);
}

void Finite(const std::string& field, const Eigen::Vector3d& v) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(v[k])) Fail(field + "." + std::string(1, "xyz"[k]), v[k], "finite");
  }
}

void ValidateInertia(const std::string& field, const Eigen::Vector3d& i) {
  for (int k = 0; k < 3; ++k) Positive(field + "." + std::string(1, "xyz"[k]), i[k], "kg m^2");
  const double tol = 1e-12 * i.sum();
  if (i.x() + i.y() < i.z() - tol || i.y() + i.z() < i.x() - tol || i.x() + i.z() < i.y() - tol) {
    Fail(field + " (triangle inequality)", i.maxCoeff(), "each moment <= the sum of the other two");
  }
}

}  // namespace

void ValidateVehicleConfig(const VehicleConfig& config) {
  const QuadrotorConfig& q = config.quad;
  Positive("quad.mass", q.mass, "kg");
  ValidateInertia("quad.inertia", q.inertia_diag);
  Positive("quad.arm_length", q.arm_length, "m");
  if (!std::isfinite(q.rotor_height)) Fail("quad.rotor_height", q.rotor_height, "finite, m");
  Positive("quad.k_f", q.k_f, "N/(rad/s)^2");
  NonNegative("quad.km_over_kf", q.km_over_kf, "m");
  Positive("quad.motor_time_constant", q.motor_time_constant, "s");
  NonNegative("quad.omega_min", q.omega_min, "rad/s");
  if (!(q.omega_max > q.omega_min) || !std::isfinite(q.omega_max)) {
    Fail("quad.omega_max", q.omega_max, "> quad.omega_min, rad/s");
  }
  for (int k = 0; k < 3; ++k) {
    NonNegative("quad.rotor_drag." + std::string(1, "xyz"[k]), q.rotor_drag[k], "1/s");
  }
  NonNegative("quad.body_drag", q.body_drag, "N/(m/s)^2");
  for (int k = 0; k < 3; ++k) {
    Positive("quad.collision_box." + std::string(1, "xyz"[k]), q.collision_box[k], "m");
  }

  const ArmConfig& a = config.arm;
  if (a.enabled) {
    const kinematics::DeltaGeometry& g = a.geometry;
    Positive("arm.base_radius", g.base_radius, "m");
    Positive("arm.effector_radius", g.effector_radius, "m");
    Positive("arm.upper_arm", g.upper_arm, "m");
    Positive("arm.lower_arm", g.lower_arm, "m");
    if (!(g.q_max > g.q_min)) Fail("arm.q_max", g.q_max, "> arm.q_min");
    if (!(g.q_min > -M_PI) || !(g.q_max < M_PI)) {
      Fail("arm.q_min", g.q_min, "with arm.q_max inside (-pi, pi) rad");
    }
    Finite("arm.mount", a.mount_B);
    NonNegative("arm.servo_mass", a.servo_mass, "kg");
    Positive("arm.upper_arm_mass", a.upper_arm_mass, "kg");
    Positive("arm.rod_mass", a.rod_mass, "kg");
    Positive("arm.platform_mass", a.platform_mass, "kg");
    Positive("arm.parallelogram_width", a.parallelogram_width, "m");
    if (!(a.parallelogram_width < 2.0 * g.effector_radius * std::sqrt(3.0))) {
      Fail("arm.parallelogram_width", a.parallelogram_width,
           "< sqrt(3) * 2 * arm.effector_radius (rods of neighbouring arms must not cross)");
    }
    Positive("arm.link_diameter", a.link_diameter, "m");
    Positive("arm.platform_thickness", a.platform_thickness, "m");
    for (int k = 0; k < 3; ++k) {
      const double qk = a.q_initial[k];
      if (!(qk >= g.q_min && qk <= g.q_max)) {
        Fail("arm.q_initial." + std::to_string(k), qk,
             "inside [arm.q_min, arm.q_max] rad");
      }
    }
    try {
      const kinematics::DeltaKinematics kinematics(g);
      if (!kinematics.TryForward(a.q_initial)) {
        Fail("arm.q_initial", a.q_initial.norm(), "a pose the linkage can close (FK fails)");
      }
    } catch (const kinematics::KinematicsError& e) {
      throw std::invalid_argument(std::string("vehicle config: arm.q_initial: ") + e.what());
    }
    const ServoConfig& s = a.servo;
    Positive("servo.velocity_limit", s.velocity_limit, "rad/s");
    Positive("servo.profile_acceleration", s.profile_acceleration, "rad/s^2");
    Positive("servo.torque_limit", s.torque_limit, "N m");
    if (s.counts_per_turn <= 0) {
      Fail("servo.counts_per_turn", s.counts_per_turn, "> 0 counts");
    }
    Positive("servo.velocity_unit", s.velocity_unit, "rad/s per count");
  }

  NonNegative("payload.mass", config.payload.mass, "kg");
  try {
    payloads::Validate(config.payload);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("vehicle config: ") + e.what());
  }
  Finite("payload.com_offset", config.payload.com_offset);
  if (config.payload.mass > 0.0) {
    ValidateInertia("payload inertia (from payload.shape)", payloads::PrincipalInertia(config.payload));
  }

  const AeroConfig& aero = config.aero;
  NonNegative("aero.air_density", aero.air_density, "kg/m^3");
  NonNegative("aero.link_cd", aero.link_cd, "");
  NonNegative("aero.platform_cd", aero.platform_cd, "");
  NonNegative("aero.payload_cd", aero.payload_cd, "");

  const WorldConfig& w = config.world;
  Positive("world.dt", w.dt, "s");
  NonNegative("world.gravity", w.gravity, "m/s^2");
  Finite("world.initial_position", w.initial_position);
  if (!std::isfinite(w.initial_yaw)) Fail("world.initial_yaw", w.initial_yaw, "finite, rad");
  if (w.initial_attitude) {
    const double n = w.initial_attitude->norm();
    if (!(std::isfinite(n) && std::abs(n - 1.0) < 1e-6)) {
      Fail("world.initial_attitude", n, "a unit quaternion (norm 1)");
    }
  }
}

}  // namespace deltabench::physics
