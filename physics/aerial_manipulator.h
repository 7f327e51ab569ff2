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
struct BodyPose {
  std::string name;  ///< "base", "upper_arm_0", "rod_0a", "platform", "payload", ...
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q_W{Eigen::Quaterniond::Identity()};
};

/// The aerial manipulator in a Bullet world: quadrotor base, rotors with motor lag, the
/// delta linkage as a closed chain of rigid bodies (maximal coordinates, MLCP/Dantzig),
/// servos, payload, drag from the wind at every body, ground.
///
/// Bullet stays behind this header (pimpl): nothing that includes it sees Bullet.
/// One instance per episode; not thread-safe (Bullet's Debian build keeps globals).
class AerialManipulator {
 public:
  /// Builds the world with the arm at `config.arm.q_initial` (placed with the closed-form
  /// kinematics), everything at rest. `wind` may be null (still air); it is not owned
  /// and must outlive this object. Throws std::invalid_argument for a bad config.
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

  /// Total mass [kg]: base + servos + links + platform + payload.
  [[nodiscard]] double TotalMass() const;
  /// Rotor speed [rad/s] at which four rotors carry TotalMass() in still air.
  [[nodiscard]] double HoverOmega() const;
  /// System centre of mass [m, W] and linear momentum [kg m/s, W] over all bodies.
  [[nodiscard]] Eigen::Vector3d SystemCom() const;
  [[nodiscard]] Eigen::Vector3d SystemMomentum() const;

  /// Sets every motor's actual and commanded speed at once (no lag), e.g. to start in
  /// hover.
  void SetMotorSpeeds(const Eigen::Vector4d& omega);

  // --- test and analysis hooks ---------------------------------------------------------
  /// Pins the base to the world with a fixed constraint (true) or frees it (false).
  void HoldBase(bool hold);
  /// Force [N, W] the hold constraint applied to the base over the last tick.
  [[nodiscard]] Eigen::Vector3d BaseHoldForce() const;
  /// Gravity on (config value) or off.
  void EnableGravity(bool enabled);
  /// Times the MLCP solver fell back to its iterative solver.
  [[nodiscard]] long solver_fallbacks() const;
  /// Poses of every body (base, upper arms, rods, platform, payload).
  [[nodiscard]] std::vector<BodyPose> BodyPoses() const;
  /// Bullet's version number (e.g. 324).
  [[nodiscard]] static int BulletVersion();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace deltabench::physics
