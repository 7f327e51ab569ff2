#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "common/enum_names.h"
#include "common/param_spec.h"
#include "kinematics/delta_geometry_spec.h"
#include "kinematics/delta_kinematics.h"
#include "payloads/payload.h"
#include "physics/arm_calibration.h"

namespace deltabench::physics {

/// The quadrotor base (model.md §1). X layout: rotor i (i = 0..3) at azimuth
/// 45° + i·90° from x_B at distance `arm_length` (0 front-left, 1 rear-left, 2 rear-right,
/// 3 front-right), yaw-moment signs s = (+1, -1, +1, -1) about +z_B.
///
/// Frame B: FLU, origin at the centre of mass of the rigid base body (the quadrotor plus
/// the three servo housings, which are rigidly part of it); p_WB is that point. Every
/// offset in B (rotor plane, arm mount) is measured from it. `mass` and `inertia_diag`
/// describe the quadrotor alone about its own centre of mass; the physics places that
/// mass so that the combined centre of mass falls on B's origin.
struct QuadrotorConfig {
  double mass{1.279};                                 ///< kg, rigid base (no arm)
  Eigen::Vector3d inertia_diag{0.013, 0.013, 0.025};  ///< kg m^2, about its own COM
  double arm_length{0.18};                            ///< m, centre to rotor
  double rotor_height{0.0};                           ///< m, rotor plane above COM
  double k_f{5.6e-6};                                 ///< N/(rad/s)^2
  double km_over_kf{0.016};                           ///< m, yaw moment per thrust
  double motor_time_constant{0.025};                  ///< s, first-order lag on omega
  double omega_min{0.0};                              ///< rad/s
  double omega_max{1100.0};                           ///< rad/s
  Eigen::Vector3d rotor_drag{0.5, 0.4, 0.0};          ///< 1/s, mass-normalised D (B)
  double body_drag{0.03};                             ///< N/(m/s)^2, quadratic
  Eigen::Vector3d collision_box{0.30, 0.30, 0.06};    ///< m, full extents (ground)
};

/// How a servo turns its velocity command into the upper arm's motion.
///
/// kDcMotor (default): the servo as hardware (model.md §2.3, servo_actuator.h): its
/// velocity PI loop at its own rate drives a DC motor through the supply's PWM; the motor's
/// rotor (reflected through the gear train) with viscous and Coulomb friction drives the
/// arm through the gear train's backlash and compliance; the torque that reaches the arm is
/// what the physics integrates.
/// kIdeal: an exact velocity source: the profile velocity is a Bullet hinge motor's target,
/// held up to torque_limit (the bench before the servo model; kept for comparison).
enum class ServoModel { kDcMotor, kIdeal };
inline constexpr EnumNames<ServoModel, 2> kServoModels{
    {{ServoModel::kDcMotor, "dc_motor"}, {ServoModel::kIdeal, "ideal"}}};

/// A Dynamixel X-series servo in velocity control mode. The defaults are ROBOTIS
/// XL330-M288-T figures (docs/model.md §2.3 cites each and argues the choice): its
/// e-manual's specifications at 5.0 V, its control table's defaults, and an open
/// identification of the same servo for what the datasheet leaves out (friction, inertia).
struct ServoConfig {
  ServoModel model{ServoModel::kDcMotor};
  // the velocity command path (both models)
  double velocity_limit{7.0};         ///< rad/s, clamp of the command (Velocity Limit)
  double profile_acceleration{60.0};  ///< rad/s^2, limit on the commanded velocity's rate
  /// rad/s, Goal Velocity's unit (0.229 rpm): the command is rounded to whole units; 0: none
  double command_quantum{0.229 * 2.0 * M_PI / 60.0};
  // kIdeal
  double torque_limit{1.0};  ///< N m, the ideal hinge motor's torque limit
  // kDcMotor: the motor and gear train (output-shaft figures)
  double supply_voltage{5.0};                       ///< V (recommended supply)
  double stall_torque{0.52};                        ///< N m at supply_voltage
  double stall_current{1.47};                       ///< A at supply_voltage
  double no_load_speed{103.0 * 2.0 * M_PI / 60.0};  ///< rad/s at supply_voltage (103 rpm)
  double coulomb_friction{0.0182};                  ///< N m at the output
  double viscous_friction{0.0059};                  ///< N m s/rad at the output
  double gear_ratio{288.4};                         ///< -, motor turns per output turn
  double rotor_inertia{2.392e-8};        ///< kg m^2, motor side (seen at the output x gear_ratio^2)
  double current_limit{1.75};            ///< A, Current Limit (1750 mA)
  double pwm_limit{1.0};                 ///< -, PWM Limit as a fraction of the supply (885 = 100 %)
  double pwm_slope{276.84};              ///< V/s, PWM Slope (140 x 1.977 mV/ms)
  double velocity_p_gain{180.0};         ///< Velocity P Gain register (K_VP = value / 128)
  double velocity_i_gain{1600.0};        ///< Velocity I Gain register (K_VI = value / 65536)
  double control_rate{8000.0};           ///< Hz, the firmware's velocity loop (not published)
  double backlash{0.25 * M_PI / 180.0};  ///< rad, full width of the output's dead band
  double stiffness{20.0};                ///< N m/rad, the gear train's torsional stiffness
  double damping{7e-4};                  ///< N m s/rad, the gear train's structural damping
};

/// How the lower arms (parallelograms of two rods) enter the Bullet model.
///
/// kEquivalentRod (default): one rigid body per lower arm along the centre line of its
/// parallelogram (elbow midpoint to platform-edge midpoint), with the two rods' mass and
/// inertia, ball-jointed at both ends (6 ball joints), and the platform's orientation held
/// to the base's by a 3-row orientation constraint: the motion the parallelograms allow.
/// The couple the parallelograms carry lies across the hinge axes, so it reaches the base
/// through the hinges either way and never loads the servos. Left out: the kinetic energy of
/// the rods' spacing turning with the base, (m_rod w^2 / 4) |omega_B x t_i|^2 per arm.
/// kTwoRods: both rods of every parallelogram as bodies with ball joints at both ends
/// (12 ball joints; the platform is held level by the rods themselves). Same motion;
/// about 1.6x the cost per step (physics_linkage_models_test compares the two).
enum class LowerArmModel { kEquivalentRod, kTwoRods };
inline constexpr EnumNames<LowerArmModel, 2> kLowerArmModels{
    {{LowerArmModel::kEquivalentRod, "equivalent_rod"}, {LowerArmModel::kTwoRods, "two_rods"}}};

/// The delta arm hanging under the base (model.md §2). Its total mass (0.103 kg by
/// default) is split as below; the servo housings are rigidly part of the base body.
/// Upper arms and lower-arm rods are modelled as solid cylinders of `link_diameter`.
struct ArmConfig {
  bool enabled{true};
  LowerArmModel lower_arm_model{LowerArmModel::kEquivalentRod};
  kinematics::DeltaGeometry geometry;
  Eigen::Vector3d mount_B{0.0, 0.0, -0.04};     ///< m, arm base (frame A origin) in B
  double servo_mass{0.021};                     ///< kg each, added to the base body
  double upper_arm_mass{0.008};                 ///< kg each
  double rod_mass{0.002};                       ///< kg each (two rods per lower arm)
  double platform_mass{0.004};                  ///< kg
  double parallelogram_width{0.03};             ///< m, spacing of the two rods of a lower arm
  double link_diameter{0.006};                  ///< m, upper arms and rods (inertia, drag)
  double platform_thickness{0.003};             ///< m, moving platform (a disc of radius r)
  Eigen::Vector3d q_initial{0.35, 0.35, 0.35};  ///< rad, initial (true) servo angles
  ServoConfig servo;
  /// The arm as built against the nominal fields above (calibration.*; zero: as nominal).
  /// The physics builds the true arm; the controller's model keeps the nominal one.
  ArmCalibration calibration;
};

/// Aerodynamic drag of the arm and payload (quadratic, F = -1/2 rho C_d A |v| v with the
/// air-relative velocity v at the body's centre and the projected area A of its shape).
/// Rotor and body drag of the base are in QuadrotorConfig.
struct AeroConfig {
  double air_density{1.225};  ///< kg/m^3
  double link_cd{1.2};        ///< -, cylinder in cross-flow (upper arms, rods; normal part)
  double platform_cd{1.17};   ///< -, disc; area pi r^2 |n.v| + 2 r t sqrt(1 - (n.v)^2)
  double payload_cd{0.47};    ///< -, payload; area projected from its shape
};

/// World and integration settings.
/// The constraint solver of the Bullet world (physics/constraint_solver.h; docs/model.md §5):
/// both solve the same mixed LCP of the same rows. kStructured: by the sparsity of J M^-1 J^T,
/// its pattern built once per constraint set, the equality rows factored with a fixed order,
/// the bounded rows (motors, stops, contacts) solved on their Schur complement by Bullet's
/// Dantzig only when present. kMlcp: Bullet's btMLCPSolver, the dense matrix rebuilt and
/// Dantzig on every row each step (the solver before; kept for comparison).
enum class ConstraintSolver { kStructured, kMlcp };
inline constexpr EnumNames<ConstraintSolver, 2> kConstraintSolvers{
    {{ConstraintSolver::kStructured, "structured"}, {ConstraintSolver::kMlcp, "mlcp"}}};

/// How the structured solver factors the equality rows A_EE: kBlock: an LDL^T in the order of
/// the constraint graph (least-degree elimination of the joints' blocks), its fill pattern
/// found once per constraint set and the update run over the pattern's contiguous runs of
/// rows; kDense: Eigen's dense Cholesky, its storage reused; kSparseGraph: Eigen's
/// SimplicialLDLT in the constraint graph's order; kSparseAmd: Eigen's SimplicialLDLT in its
/// approximate-minimum-degree order. The same matrix, the same solution up to rounding.
enum class SolverFactor { kBlock, kDense, kSparseGraph, kSparseAmd };
inline constexpr EnumNames<SolverFactor, 4> kSolverFactors{{{SolverFactor::kBlock, "block"},
                                                            {SolverFactor::kDense, "dense"},
                                                            {SolverFactor::kSparseGraph, "graph"},
                                                            {SolverFactor::kSparseAmd, "amd"}}};

struct WorldConfig {
  double dt{0.001};                                 ///< s, physics step
  double gravity{9.81};                             ///< m/s^2
  bool ground{true};                                ///< ground plane at z = 0 (vehicle contact)
  Eigen::Vector3d initial_position{0.0, 0.0, 1.0};  ///< m, base COM at t = 0
  double initial_yaw{0.0};                          ///< rad
  /// Attitude of the base at t = 0 (body -> world), e.g. a trim's (physics/trim.h); unset:
  /// level at initial_yaw. The arm and payload are placed rigidly with the base.
  std::optional<Eigen::Quaterniond> initial_attitude;
  ConstraintSolver solver{ConstraintSolver::kStructured};
  SolverFactor solver_factor{SolverFactor::kBlock};
};

/// Everything the physics needs to build one vehicle.
struct VehicleConfig {
  QuadrotorConfig quad;
  ArmConfig arm;
  payloads::PayloadSpec payload;
  AeroConfig aero;
  WorldConfig world;
};

/// The servo's keys (servo.*), mounted in VehicleSpecs.
const params::SpecList<ServoConfig>& ServoSpecs();

/// The keys of the vehicle (world.*, quad.*, arm.*, servo.*, calibration.*, aero.*, and the
/// payload's), each with its unit, range and help: the one place they are declared
/// (common/param_spec.h).
const params::SpecList<VehicleConfig>& VehicleSpecs();

}  // namespace deltabench::physics
