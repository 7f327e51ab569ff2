// The vehicle's keys: one entry per field, its unit, range and help.

#include "physics/vehicle_config.h"

namespace deltabench::physics {
namespace {

using params::Above;
using params::Between;
using params::SpecList;

using params::AddNumbers;
using params::NumberRow;

SpecList<ServoConfig> BuildServoSpecs();

SpecList<WorldConfig> WorldSpecs() {
  using W = WorldConfig;
  static const NumberRow<W> step[] = {
      {"world.dt", &W::dt, {1e-5, 0.01}, "s", "physics step"},
      {"world.gravity", &W::gravity, Above(0.0, 30.0), "m/s^2",
       "gravitational acceleration (along -z)"},
  };
  SpecList<W> specs;
  AddNumbers(&specs, step);
  specs.push_back(params::Boolean<W>("world.ground", &W::ground, "ground plane at z = 0"));
  specs.push_back(params::Vector3<W>("world.initial_position", &W::initial_position, -1e4, 1e4, "m",
                                     "base position at t = 0 (world, ENU)"));
  specs.push_back(params::Number<W>("world.initial_yaw", &W::initial_yaw, -M_PI, M_PI, "rad",
                                    "base yaw at t = 0"));
  specs.push_back(params::Enum<W, ConstraintSolver>(
      "world.solver", &W::solver, {ConstraintSolver::kStructured, ConstraintSolver::kMlcp},
      [](ConstraintSolver s) { return NameOf(kConstraintSolvers, s); },
      "constraint solver: structured (J M^-1 J^T by its sparsity, pattern kept per constraint "
      "set, bounded rows on their Schur complement) or mlcp (Bullet's dense btMLCPSolver, the "
      "solver before); the same rows and the same solution up to rounding"));
  specs.push_back(params::Enum<W, SolverFactor>(
      "world.solver_factor", &W::solver_factor,
      {SolverFactor::kBlock, SolverFactor::kDense, SolverFactor::kSparseGraph,
       SolverFactor::kSparseAmd},
      [](SolverFactor f) { return NameOf(kSolverFactors, f); },
      "world.solver = structured: the equality rows' factor, block (LDL^T in the constraint "
      "graph's order over its fill pattern), dense (Eigen's Cholesky, storage reused), graph "
      "(Eigen's sparse LDL^T in the constraint graph's order) or amd (Eigen's sparse LDL^T, "
      "approximate minimum degree); the same solution up to rounding"));
  return specs;
}

SpecList<QuadrotorConfig> QuadSpecs() {
  using Q = QuadrotorConfig;
  static const NumberRow<Q> rotors[] = {
      {"quad.arm_length", &Q::arm_length, {0.01, 5.0}, "m", "centre to rotor axis"},
      {"quad.rotor_height",
       &Q::rotor_height,
       {-1.0, 1.0},
       "m",
       "rotor plane above the base centre of mass"},
      {"quad.k_f", &Q::k_f, {1e-9, 1e-2}, "N/(rad/s)^2", "thrust coefficient"},
      {"quad.km_over_kf", &Q::km_over_kf, Above(0.0, 1.0), "m", "yaw moment per unit thrust"},
      {"quad.motor_time_constant",
       &Q::motor_time_constant,
       {1e-4, 1.0},
       "s",
       "first-order lag of the rotor speed"},
      {"quad.omega_min", &Q::omega_min, {0.0, 1e4}, "rad/s", "lowest rotor speed"},
      {"quad.omega_max", &Q::omega_max, {1.0, 1e4}, "rad/s", "highest rotor speed"},
  };
  SpecList<Q> specs{
      params::Number<Q>("quad.mass", &Q::mass, 0.01, 100.0, "kg",
                        "rigid base mass (without the arm)"),
      params::Vector3<Q>("quad.inertia", &Q::inertia_diag, 1e-6, 100.0, "kg m^2",
                         "principal moments of inertia of the base"),
  };
  AddNumbers(&specs, rotors);
  specs.push_back(params::Vector3<Q>("quad.rotor_drag", &Q::rotor_drag, 0.0, 10.0, "1/s",
                                     "mass-normalised rotor drag D (body axes)"));
  specs.push_back(params::Number<Q>("quad.body_drag", &Q::body_drag, 0.0, 10.0, "N/(m/s)^2",
                                    "quadratic body drag coefficient"));
  specs.push_back(params::Vector3<Q>("quad.collision_box", &Q::collision_box, 1e-3, 10.0, "m",
                                     "full extents of the base's collision box"));
  return specs;
}

SpecList<ArmConfig> ArmSpecs() {
  using A = ArmConfig;
  static const NumberRow<A> masses[] = {
      {"arm.servo_mass",
       &A::servo_mass,
       {0.0, 5.0},
       "kg",
       "mass of one servo housing (part of the base body)"},
      {"arm.upper_arm_mass", &A::upper_arm_mass, {1e-5, 5.0}, "kg", "mass of one upper arm"},
      {"arm.rod_mass", &A::rod_mass, {1e-5, 5.0}, "kg", "mass of one lower-arm rod (two per arm)"},
      {"arm.platform_mass", &A::platform_mass, {1e-5, 5.0}, "kg", "mass of the moving platform"},
      {"arm.parallelogram_width",
       &A::parallelogram_width,
       {1e-3, 0.5},
       "m",
       "spacing of the two rods of a lower arm"},
  };
  static const NumberRow<A> links[] = {
      {"arm.link_diameter",
       &A::link_diameter,
       {1e-4, 0.1},
       "m",
       "diameter of the upper arms and rods (inertia, drag)"},
      {"arm.platform_thickness",
       &A::platform_thickness,
       {1e-4, 0.1},
       "m",
       "thickness of the moving platform disc"},
  };
  SpecList<A> specs{
      params::Boolean<A>("arm.enabled", &A::enabled,
                         "fly with the delta arm (false: a plain quadrotor)"),
  };
  params::MountAll(&specs, kinematics::DeltaGeometrySpecs(), &A::geometry);
  specs.push_back(params::Vector3<A>("arm.mount", &A::mount_B, -2.0, 2.0, "m",
                                     "arm base (frame A origin) in the body frame"));
  AddNumbers(&specs, masses);
  specs.push_back(params::Enum<A, LowerArmModel>(
      "arm.lower_arm_model", &A::lower_arm_model,
      {LowerArmModel::kEquivalentRod, LowerArmModel::kTwoRods},
      [](LowerArmModel m) { return NameOf(kLowerArmModels, m); },
      "lower arms as one body per parallelogram with both rods' mass and the platform's "
      "orientation held to the base (6 ball joints), or as two rods each (12 ball joints); same "
      "motion, the second at about 1.6x the cost per step"));
  AddNumbers(&specs, links);
  specs.push_back(params::Vector3<A>("arm.q_initial", &A::q_initial, -M_PI, M_PI, "rad",
                                     "servo angles at t = 0"));
  return specs;
}

// the arm as built: each key the true value minus the nominal one (arm_calibration.h)
SpecList<ArmCalibration> CalibrationSpecs() {
  using C = ArmCalibration;
  return {
      params::Vector3<C>("calibration.servo_zero", &C::servo_zero, -0.5, 0.5, "rad",
                         "zero offset of servos 0, 1, 2: true hinge angle minus the angle the "
                         "servo reports (the encoder reads q_true - offset)"),
      params::Vector3<C>("calibration.upper_arm", &C::upper_arm, -0.05, 0.05, "m",
                         "true length of upper arms 0, 1, 2 minus arm.upper_arm"),
      params::Vector3<C>("calibration.lower_arm", &C::lower_arm, -0.05, 0.05, "m",
                         "true length of lower arms 0, 1, 2 minus arm.lower_arm"),
      params::Vector3<C>("calibration.mount_position", &C::mount_position, -0.05, 0.05, "m",
                         "true position of the arm base in the body frame minus arm.mount"),
      params::Vector3<C>("calibration.mount_attitude", &C::mount_attitude, -0.5, 0.5, "rad",
                         "roll, pitch, yaw of the arm base's true axes against the body axes "
                         "(R_BA = Rz(yaw) Ry(pitch) Rx(roll))"),
      params::Vector3<C>("calibration.payload_com", &C::payload_com, -0.1, 0.1, "m",
                         "true centre of mass of a rigid payload minus payload.com_offset "
                         "(platform axes)"),
  };
}

// the dc_motor servo's motor, gear train and firmware (docs/model.md §2.3)
const NumberRow<ServoConfig> kMotorRows[] = {
    {"servo.supply_voltage",
     &ServoConfig::supply_voltage,
     {0.1, 100.0},
     "V",
     "servo supply voltage"},
    {"servo.stall_torque",
     &ServoConfig::stall_torque,
     {1e-4, 100.0},
     "N m",
     "stall torque at the supply voltage (datasheet)"},
    {"servo.stall_current",
     &ServoConfig::stall_current,
     {1e-4, 100.0},
     "A",
     "stall current at the supply voltage (datasheet)"},
    {"servo.no_load_speed",
     &ServoConfig::no_load_speed,
     {0.01, 1000.0},
     "rad/s",
     "no-load speed at the supply voltage (datasheet)"},
    {"servo.coulomb_friction",
     &ServoConfig::coulomb_friction,
     {0.0, 10.0},
     "N m",
     "Coulomb friction at the output"},
    {"servo.gear_ratio",
     &ServoConfig::gear_ratio,
     {1.0, 1e5},
     "",
     "gear ratio (motor turns per output turn)"},
    {"servo.rotor_inertia",
     &ServoConfig::rotor_inertia,
     {1e-12, 1e-2},
     "kg m^2",
     "the motor's rotor inertia (seen at the output times gear_ratio^2)"},
    {"servo.viscous_friction",
     &ServoConfig::viscous_friction,
     {0.0, 10.0},
     "N m s/rad",
     "viscous friction at the output"},
    {"servo.current_limit", &ServoConfig::current_limit, {1e-4, 100.0}, "A", "motor current limit"},
    {"servo.pwm_limit",
     &ServoConfig::pwm_limit,
     {0.01, 1.0},
     "",
     "largest PWM duty (fraction of the supply)"},
    {"servo.pwm_slope",
     &ServoConfig::pwm_slope,
     {1.0, 1e7},
     "V/s",
     "largest rate of change of the motor voltage"},
    {"servo.velocity_p_gain",
     &ServoConfig::velocity_p_gain,
     {0.0, 16383.0},
     "",
     "velocity loop P gain, control-table value (K_VP = value / 128)"},
    {"servo.velocity_i_gain",
     &ServoConfig::velocity_i_gain,
     {0.0, 16383.0},
     "",
     "velocity loop I gain, control-table value (K_VI = value / 65536)"},
    {"servo.control_rate",
     &ServoConfig::control_rate,
     {1.0, 1e5},
     "Hz",
     "rate of the servo's velocity loop"},
    {"servo.backlash",
     &ServoConfig::backlash,
     {0.0, 0.5},
     "rad",
     "backlash of the gear train at the output (full width of the dead band)"},
    {"servo.stiffness",
     &ServoConfig::stiffness,
     {1e-3, 1e6},
     "N m/rad",
     "torsional stiffness of the gear train at the output"},
    {"servo.damping",
     &ServoConfig::damping,
     {0.0, 100.0},
     "N m s/rad",
     "structural damping of the gear train"},
};

SpecList<ServoConfig> BuildServoSpecs() {
  using S = ServoConfig;
  static const NumberRow<S> command[] = {
      {"servo.velocity_limit", &S::velocity_limit, {0.01, 100.0}, "rad/s", "servo speed limit"},
      {"servo.profile_acceleration",
       &S::profile_acceleration,
       {0.01, 1e5},
       "rad/s^2",
       "acceleration of the servo's velocity profile"},
      {"servo.command_quantum",
       &S::command_quantum,
       {0.0, 1.0},
       "rad/s",
       "unit of the velocity command register (the command is rounded to it; 0: exact)"},
      {"servo.torque_limit",
       &S::torque_limit,
       {1e-4, 100.0},
       "N m",
       "torque limit of the ideal servo (servo.model = ideal)"},
  };
  SpecList<S> specs{params::Enum<S, ServoModel>(
      "servo.model", &S::model, {ServoModel::kDcMotor, ServoModel::kIdeal},
      [](ServoModel m) { return NameOf(kServoModels, m); },
      "dc_motor: velocity PI loop, DC motor, rotor inertia, friction, backlash and gear "
      "compliance (the servo as hardware); ideal: an exact velocity source up to "
      "servo.torque_limit")};
  AddNumbers(&specs, command);
  AddNumbers(&specs, kMotorRows);
  return specs;
}

SpecList<AeroConfig> AeroSpecs() {
  using A = AeroConfig;
  static const NumberRow<A> drag[] = {
      {"aero.air_density", &A::air_density, {0.0, 5.0}, "kg/m^3", "air density"},
      {"aero.link_cd",
       &A::link_cd,
       {0.0, 5.0},
       "",
       "drag coefficient of arm links (cylinder in cross-flow)"},
      {"aero.platform_cd",
       &A::platform_cd,
       {0.0, 5.0},
       "",
       "drag coefficient of the moving platform (disc)"},
      {"aero.payload_cd", &A::payload_cd, {0.0, 5.0}, "", "drag coefficient of the payload"},
  };
  return params::Numbers(drag);
}

SpecList<VehicleConfig> BuildVehicleSpecs() {
  using V = VehicleConfig;
  SpecList<V> specs;
  params::MountAll(&specs, WorldSpecs(), &V::world);
  params::MountAll(&specs, QuadSpecs(), &V::quad);
  params::MountAll(&specs, ArmSpecs(), &V::arm);
  params::MountAll(
      &specs, ServoSpecs(), [](auto& v) -> auto& { return v.arm.servo; });
  params::MountAll(
      &specs, CalibrationSpecs(), [](auto& v) -> auto& { return v.arm.calibration; });
  params::MountAll(&specs, AeroSpecs(), &V::aero);
  params::MountAll(&specs, payloads::Specs(), &V::payload);
  return specs;
}

}  // namespace

const params::SpecList<ServoConfig>& ServoSpecs() {
  static const params::SpecList<ServoConfig> specs = BuildServoSpecs();
  return specs;
}

const params::SpecList<VehicleConfig>& VehicleSpecs() {
  static const params::SpecList<VehicleConfig> specs = BuildVehicleSpecs();
  return specs;
}

}  // namespace deltabench::physics
