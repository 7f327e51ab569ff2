#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "physics/truth_state.h"
#include "physics/vehicle_config.h"
#include "wind/wind_field.h"

namespace deltabench::physics {

/// Pose of one simulated body, for rendering and tests.
///
/// p_W is the body's centre of mass. q_W is the body's frame: for "base" frame B; for
/// "upper_arm_i" x from shoulder to elbow and y along the hinge axis (tangential); for
/// "rod_ia"/"rod_ib" x from the elbow end to the platform end (with the equivalent-rod
/// lower arms, ArmConfig::lower_arm_model, the two rods are placed half the rod spacing
/// either side of the simulated centre-line body, each with half its mass); for "platform" and
/// "payload" the axes of frame A (parallel to B at rest) at attach. "payload" is the
/// attached payload or the last released one; an older released payload is
/// "payload_dropped_N" (N = 1, 2, ... in release order). An attached cable adds a massless
/// "cable" entry: p_W its midpoint, q_W's x axis from the anchor down to the payload's
/// centre of mass, `length` the anchor-to-centre-of-mass distance.
struct BodyPose {
  std::string name;  ///< "base", "upper_arm_0", "rod_0a", "platform", "payload", "cable", ...
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};            ///< m, centre of mass
  Eigen::Quaterniond q_W{Eigen::Quaterniond::Identity()};  ///< body -> world
  Eigen::Vector3d v_W{Eigen::Vector3d::Zero()};            ///< m/s, centre of mass
  Eigen::Vector3d omega_W{Eigen::Vector3d::Zero()};        ///< rad/s, world frame
  double mass{0.0};                                        ///< kg
  double length{0.0};                                      ///< m, "cable" only
};

/// The aerial manipulator in a Bullet world: quadrotor base, rotors with motor lag, the
/// delta linkage as a closed chain of rigid bodies (maximal coordinates, MLCP/Dantzig;
/// lower arms as in physics::LowerArmModel),
/// servos, payload, drag from the wind at every body, ground.
///
/// Bullet stays behind this header (pimpl): nothing that includes it sees Bullet.
/// One instance per episode; not thread-safe (Bullet's Debian build keeps globals).
///
/// Frames: B's origin is the centre of mass of the rigid base body (quadrotor + the three
/// servo housings), so TruthState::p_WB is that point; frame A = B shifted by
/// ArmConfig::mount_B (the nominal arm base). The arm is built as built
/// (ArmConfig::calibration, physics/arm_calibration.h): on the base's true frame (mount_B +
/// mount_position, turned by mount_attitude), with each leg's true lengths, placed with
/// kinematics::AsBuiltDelta; zero errors build the nominal arm. Joint angle q_i follows
/// kinematics::DeltaKinematics (below the horizontal positive) in the true base frame.
/// One Step() is one Bullet step of world.dt (no substeps); every external force (thrust,
/// drag) is applied exactly once per tick, wind sampled at t = tick * dt (the start of the
/// tick), after one WindField::Advance per tick. Without an arm (ArmConfig::enabled =
/// false) the servo housings are left out too and a payload, if any, is fixed to the base at
/// mount_B + com_offset (as built: the true mount and centre of mass).
///
/// Payload: `config.payload` with mass > 0 is attached at construction; AttachPayload and
/// ReleasePayload change it between ticks. A rigid payload on the platform is merged into
/// the platform's rigid body while attached (combined mass, centre of mass and inertia, the
/// ball joints' pivots moved with the body frame: no joint rows in the solve); release splits
/// it again, both parts keeping their velocities in the common rigid motion. Without an arm a
/// rigid payload is its own body on a fixed joint to the base; a cable payload hangs on a
/// rigid link (ball joint at the anchor) or on a spring-damper applied as forces each tick
/// (see payloads::CableModel). A released payload
/// stays in the world as a free body (drag still acts, it can land on the ground; its
/// ground contact is never the vehicle's).
class AerialManipulator {
 public:
  /// Builds the world with the arm at `config.arm.q_initial` (placed with the closed-form
  /// kinematics), the base at world.initial_position with world.initial_attitude (level at
  /// initial_yaw when unset) and the arm and payload rigidly with it, everything at rest. `wind`
  /// may be null (still air); it is not owned and must outlive this object. Throws
  /// std::invalid_argument for a bad config.
  AerialManipulator(const VehicleConfig& config, wind::WindField* wind);
  ~AerialManipulator();
  AerialManipulator(const AerialManipulator&) = delete;
  AerialManipulator& operator=(const AerialManipulator&) = delete;

  /// Motor speed commands [rad/s], clamped to [omega_min, omega_max]; held until changed.
  void SetMotorCommands(const Eigen::Vector4d& omega_cmd);
  /// Servo velocity commands [rad/s] (velocity mode); held until changed.
  void SetServoVelocityCommands(const Eigen::Vector3d& q_dot_cmd);

  /// One physics tick of `config.world.dt`: wind and drag, rotor forces, servo loops,
  /// Bullet step, state update.
  void Step();

  [[nodiscard]] const TruthState& state() const;
  [[nodiscard]] const VehicleConfig& config() const;

  /// Total mass [kg]: base + servos + links + platform + the attached payload.
  [[nodiscard]] double TotalMass() const;
  /// Rotor speed [rad/s] at which four rotors carry TotalMass() in still air.
  /// (The rotor-drag model keeps the mass and hover speed of construction: attaching or
  /// releasing a payload does not change the rotors.)
  [[nodiscard]] double HoverOmega() const;

  /// Attaches a payload now (between two ticks): a new body of `spec` appears, rigid at the
  /// platform's point com_offset + calibration.payload_com (the platform's axes) or, for a
  /// cable, cable_length straight below the anchor (along -z_W); it moves with the
  /// platform's velocity at that point (its angular velocity: the platform's when rigid,
  /// zero on a cable). Bodies released earlier stay in the world. Throws std::logic_error
  /// if a payload is attached and std::invalid_argument for a spec with mass <= 0 or an
  /// unphysical one.
  void AttachPayload(const payloads::PayloadSpec& spec);
  /// Releases the attached payload now (between two ticks) by removing its joint or cable:
  /// it flies on with the velocity it has (linear momentum of every body unchanged).
  /// Throws std::logic_error when none is attached.
  void ReleasePayload();
  [[nodiscard]] bool payload_attached() const;
  /// Checks that `spec` can be attached in a world of step `dt` [s]: mass > 0, physical
  /// (payloads::Validate), a spring-damper cable with sqrt(k/m) dt <= 0.5 and c dt / m <=
  /// 0.5 (its force is integrated explicitly). Throws std::invalid_argument naming the field.
  static void CheckPayload(const payloads::PayloadSpec& spec, double dt);
  /// The spec of the attached payload as built (a rigid one's com_offset moved by
  /// calibration.payload_com); throws std::logic_error when none is attached.
  [[nodiscard]] const payloads::PayloadSpec& attached_payload() const;

  /// System centre of mass [m, W] and linear momentum [kg m/s, W] over all bodies
  /// (released payloads included).
  [[nodiscard]] Eigen::Vector3d SystemCom() const;
  [[nodiscard]] Eigen::Vector3d SystemMomentum() const;

  /// Sets every motor's actual and commanded speed at once (no lag), e.g. to start in
  /// hover.
  void SetMotorSpeeds(const Eigen::Vector4d& omega);

  // --- test and analysis hooks ---------------------------------------------------------
  /// Pins the base to the world with a fixed constraint (true) or frees it (false).
  void HoldBase(bool hold);
  /// Force [N, W] the hold constraint applied to the base over the last tick (zero when
  /// not held). Read from the constraint's joint feedback; tests check it against the
  /// momentum balance.
  [[nodiscard]] Eigen::Vector3d BaseHoldForce() const;
  /// Torque [N m, W] about the base COM that the hold constraint applied over the last tick.
  [[nodiscard]] Eigen::Vector3d BaseHoldTorque() const;
  /// Adds `delta_v_W` [m/s, W] to the velocity of the payload's centre of mass (an impulse
  /// m delta_v at it; for a cable the joint redistributes it on the next tick), e.g. to
  /// start a swing. Throws std::logic_error when there is no payload.
  void KickPayload(const Eigen::Vector3d& delta_v_W);
  /// Gravity on (config value) or off.
  void EnableGravity(bool enabled);
  /// Times the MLCP solver fell back to its iterative solver.
  [[nodiscard]] long solver_fallbacks() const;
  /// world.solver = structured: the constraint sets it built a pattern for, and the rows
  /// (all, bounded) of the last step's solve; 0 with world.solver = mlcp.
  [[nodiscard]] long solver_pattern_builds() const;
  [[nodiscard]] int solver_rows() const;
  [[nodiscard]] int solver_bounded_rows() const;
  /// world.solver = structured: also solve every step's rows with the dense MLCP (the
  /// solver before) and record the largest difference of the impulses [N s], the largest
  /// impulse, and the steps compared (test hook; no effect with world.solver = mlcp).
  void CrossCheckSolver(bool on);
  struct SolverCrossCheck {
    long steps{0};
    long failures{0};
    double impulse_difference{0.0};
    double impulse_max{0.0};
  };
  [[nodiscard]] SolverCrossCheck solver_cross_check() const;
  /// Poses of every body (base, upper arms, rods, platform, payloads, then the cable).
  [[nodiscard]] std::vector<BodyPose> BodyPoses() const;
  /// Bullet's version number (e.g. 324).
  [[nodiscard]] static int BulletVersion();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace deltabench::physics
