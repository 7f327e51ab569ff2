// The vehicle's keys: one entry per field, its unit, range and help.

#include "physics/vehicle_config.h"

namespace deltabench::physics {
namespace {

using params::Above;
using params::Between;
using params::SpecList;

SpecList<WorldConfig> WorldSpecs() {
  using W = WorldConfig;
  return {
      params::Number<W>("world.dt", &W::dt, 1e-5, 0.01, "s", "physics step"),
      params::Number<W>("world.gravity", &W::gravity, Above(0.0, 30.0), "m/s^2",
                        "gravitational acceleration (along -z)"),
      params::Boolean<W>("world.ground", &W::ground, "ground plane at z = 0"),
      params::Vector3<W>("world.initial_position", &W::initial_position, -1e4, 1e4, "m",
                         "base position at t = 0 (world, ENU)"),
      params::Number<W>("world.initial_yaw", &W::initial_yaw, -M_PI, M_PI, "rad",
                        "base yaw at t = 0"),
  };
}

SpecList<QuadrotorConfig> QuadSpecs() {
  using Q = QuadrotorConfig;
  return {
      params::Number<Q>("quad.mass", &Q::mass, 0.01, 100.0, "kg",
                        "rigid base mass (without the arm)"),
      params::Vector3<Q>("quad.inertia", &Q::inertia_diag, 1e-6, 100.0, "kg m^2",
                         "principal moments of inertia of the base"),
      params::Number<Q>("quad.arm_length", &Q::arm_length, 0.01, 5.0, "m",
                        "centre to rotor axis"),
      params::Number<Q>("quad.rotor_height", &Q::rotor_height, -1.0, 1.0, "m",
                        "rotor plane above the base centre of mass"),
      params::Number<Q>("quad.k_f", &Q::k_f, 1e-9, 1e-2, "N/(rad/s)^2", "thrust coefficient"),
      params::Number<Q>("quad.km_over_kf", &Q::km_over_kf, Above(0.0, 1.0), "m",
                        "yaw moment per unit thrust"),
      params::Number<Q>("quad.motor_time_constant", &Q::motor_time_constant, 1e-4, 1.0, "s",
                        "first-order lag of the rotor speed"),
      params::Number<Q>("quad.omega_min", &Q::omega_min, 0.0, 1e4, "rad/s", "lowest rotor speed"),
      params::Number<Q>("quad.omega_max", &Q::omega_max, 1.0, 1e4, "rad/s",
                        "highest rotor speed"),
      params::Vector3<Q>("quad.rotor_drag", &Q::rotor_drag, 0.0, 10.0, "1/s",
                         "mass-normalised rotor drag D (body axes)"),
      params::Number<Q>("quad.body_drag", &Q::body_drag, 0.0, 10.0, "N/(m/s)^2",
                        "quadratic body drag coefficient"),
      params::Vector3<Q>("quad.collision_box", &Q::collision_box, 1e-3, 10.0, "m",
                         "full extents of the base's collision box"),
  };
}

SpecList<ArmConfig> ArmSpecs() {
  using A = ArmConfig;
  SpecList<A> specs{
      params::Boolean<A>("arm.enabled", &A::enabled,
                         "fly with the delta arm (false: a plain quadrotor)"),
  };
  params::MountAll(&specs, kinematics::DeltaGeometrySpecs(), &A::geometry);
  const SpecList<A> rest{
      params::Vector3<A>("arm.mount", &A::mount_B, -2.0, 2.0, "m",
                         "arm base (frame A origin) in the body frame"),
      params::Number<A>("arm.servo_mass", &A::servo_mass, 0.0, 5.0, "kg",
                        "mass of one servo housing (part of the base body)"),
      params::Number<A>("arm.upper_arm_mass", &A::upper_arm_mass, 1e-5, 5.0, "kg",
                        "mass of one upper arm"),
      params::Number<A>("arm.rod_mass", &A::rod_mass, 1e-5, 5.0, "kg",
                        "mass of one lower-arm rod (two per arm)"),
      params::Number<A>("arm.platform_mass", &A::platform_mass, 1e-5, 5.0, "kg",
                        "mass of the moving platform"),
      params::Number<A>("arm.parallelogram_width", &A::parallelogram_width, 1e-3, 0.5, "m",
                        "spacing of the two rods of a lower arm"),
      params::Enum<A, LowerArmModel>(
          "arm.lower_arm_model", &A::lower_arm_model,
          {LowerArmModel::kEquivalentRod, LowerArmModel::kTwoRods},
          [](LowerArmModel m) { return NameOf(kLowerArmModels, m); },
          "lower arms as one body per parallelogram with both rods' mass and the platform's "
          "orientation held to the base (6 ball joints), or as two rods each (12 ball joints); "
          "same motion, the second at about 1.6x the cost per step"),
      params::Number<A>("arm.link_diameter", &A::link_diameter, 1e-4, 0.1, "m",
                        "diameter of the upper arms and rods (inertia, drag)"),
      params::Number<A>("arm.platform_thickness", &A::platform_thickness, 1e-4, 0.1, "m",
                        "thickness of the moving platform disc"),
      params::Vector3<A>("arm.q_initial", &A::q_initial, -M_PI, M_PI, "rad",
                         "servo angles at t = 0"),
  };
  specs.insert(specs.end(), rest.begin(), rest.end());
  return specs;
}

SpecList<ServoConfig> ServoSpecs() {
  using S = ServoConfig;
  return {
      params::Number<S>("servo.velocity_limit", &S::velocity_limit, 0.01, 100.0, "rad/s",
                        "servo speed limit"),
      params::Number<S>("servo.profile_acceleration", &S::profile_acceleration, 0.01, 1e5,
                        "rad/s^2", "acceleration of the servo's velocity profile"),
      params::Number<S>("servo.torque_limit", &S::torque_limit, 1e-4, 100.0, "N m",
                        "servo torque limit"),
      params::Integer<S>("servo.counts_per_turn", &S::counts_per_turn, 16, 1 << 24, "",
                         "encoder counts per turn"),
      params::Number<S>("servo.velocity_unit", &S::velocity_unit, 1e-6, 1.0, "rad/s",
                        "resolution of the velocity feedback"),
  };
}

SpecList<AeroConfig> AeroSpecs() {
  using A = AeroConfig;
  return {
      params::Number<A>("aero.air_density", &A::air_density, 0.0, 5.0, "kg/m^3", "air density"),
      params::Number<A>("aero.link_cd", &A::link_cd, 0.0, 5.0, "",
                        "drag coefficient of arm links (cylinder in cross-flow)"),
      params::Number<A>("aero.platform_cd", &A::platform_cd, 0.0, 5.0, "",
                        "drag coefficient of the moving platform (disc)"),
      params::Number<A>("aero.payload_cd", &A::payload_cd, 0.0, 5.0, "",
                        "drag coefficient of the payload"),
  };
}

SpecList<VehicleConfig> BuildVehicleSpecs() {
  using V = VehicleConfig;
  SpecList<V> specs;
  params::MountAll(&specs, WorldSpecs(), &V::world);
  params::MountAll(&specs, QuadSpecs(), &V::quad);
  params::MountAll(&specs, ArmSpecs(), &V::arm);
  params::MountAll(&specs, ServoSpecs(), [](auto& v) -> auto& { return v.arm.servo; });
  params::MountAll(&specs, AeroSpecs(), &V::aero);
  params::MountAll(&specs, payloads::Specs(), &V::payload);
  return specs;
}

}  // namespace

const params::SpecList<VehicleConfig>& VehicleSpecs() {
  static const params::SpecList<VehicleConfig> specs = BuildVehicleSpecs();
  return specs;
}

}  // namespace deltabench::physics
