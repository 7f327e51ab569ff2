#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "estimator/state_estimator.h"

namespace deltabench::control {

/// What the controller under test may know: the flight computer's state estimate and the
/// sensor outputs it comes from, nothing else. Frames: W world (ENU), B body (FLU), A arm
/// base (parallel to B). Every stamp says when that sensor last produced a sample; values
/// hold their last sample between samples (a zero-order hold, as on a real flight
/// computer).
struct Observation {
  double t{0.0};  ///< s, controller time (the tick at which Update is called)

  /// The base state as the flight computer's estimator (`estimator.type`) gives it: the
  /// IMU propagated and the delayed motion capture fused at its stamp (ekf, complementary),
  /// or the latest mocap sample and gyro as they arrive (raw). What the built-in
  /// controllers fly on: position, velocity, attitude and the bias-corrected body rates.
  estimator::StateEstimate estimate;

  // motion capture as delivered (pose with latency; velocity by the mocap system's
  // differentiation)
  double mocap_stamp{-1.0};                                      ///< s, time of the pose
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};                 ///< m
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};       ///< body -> world
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};                 ///< m/s, world

  // IMU (body frame)
  double imu_stamp{-1.0};                                  ///< s
  Eigen::Vector3d specific_force_B{0.0, 0.0, 9.81};        ///< m/s^2, a - g in B (with bias)
  Eigen::Vector3d omega_B{Eigen::Vector3d::Zero()};        ///< rad/s, gyro (with bias)

  // servo encoders
  double servo_stamp{-1.0};                                ///< s
  Eigen::Vector3d servo_q{Eigen::Vector3d::Zero()};        ///< rad, quantised
  Eigen::Vector3d servo_q_dot{Eigen::Vector3d::Zero()};    ///< rad/s, quantised

  // what the flight computer knows of the motors (its own last command)
  Eigen::Vector4d motor_command{Eigen::Vector4d::Zero()};  ///< rad/s
};

/// References from the planner, for the base and the end-effector.
struct Reference {
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};  ///< m
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};  ///< m/s
  Eigen::Vector3d a_WB{Eigen::Vector3d::Zero()};  ///< m/s^2
  Eigen::Vector3d j_WB{Eigen::Vector3d::Zero()};  ///< m/s^3
  double yaw{0.0};                                ///< rad
  double yaw_rate{0.0};                           ///< rad/s

  /// End-effector reference: in frame A (relative to the arm base) or in the world.
  enum class EffectorFrame { kArm, kWorld };
  EffectorFrame effector_frame{EffectorFrame::kArm};
  Eigen::Vector3d p_E{0.0, 0.0, -0.11};           ///< m, in effector_frame
  Eigen::Vector3d v_E{Eigen::Vector3d::Zero()};   ///< m/s
  Eigen::Vector3d a_E{Eigen::Vector3d::Zero()};   ///< m/s^2
};

/// What the controller returns: collective thrust and body rates for the shared rate
/// loop, and servo velocity commands for the arm.
struct Command {
  double thrust{0.0};                                    ///< N, collective, along +z_B
  Eigen::Vector3d body_rates{Eigen::Vector3d::Zero()};   ///< rad/s, desired, B
  /// Optional body-torque feed-forward for the rate loop [N m, B] (zero if unused).
  Eigen::Vector3d torque_ff{Eigen::Vector3d::Zero()};
  Eigen::Vector3d servo_velocity{Eigen::Vector3d::Zero()};  ///< rad/s
};

/// A steady flight condition held before the first Update (Controller::Trim): what a flight
/// computer that has been flying there for a while would know. Frames as Observation.
/// Built by the bench from the trim solver (physics/trim.h) and the reference at t.
struct TrimPoint {
  double t{0.0};                                            ///< s, time of the first Update
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m, base position (W)
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};            ///< m/s, base velocity (W), 0 at a trim
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< trim attitude, body -> world
  double thrust{0.0};                                       ///< N, collective along +z_B
  /// rad/s, rotor speeds at the trim (= the flight computer's last motor commands)
  Eigen::Vector4d motor_omega{Eigen::Vector4d::Zero()};
  /// N, W: steady external force on the vehicle besides thrust and weight (mean-wind drag
  /// on rotors, base, arm and payload)
  Eigen::Vector3d force_W{Eigen::Vector3d::Zero()};
  /// N m, B: steady external moment about the base origin besides the rotors' (drag
  /// moments and the weight moments of the arm and payload about the base origin)
  Eigen::Vector3d torque_B{Eigen::Vector3d::Zero()};
  Eigen::Vector3d servo_q{Eigen::Vector3d::Zero()};  ///< rad, arm joint angles at the trim
  Reference reference;                               ///< the planner's reference at t
};

/// The controller under test: flight and arm, one object.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Back to the state right after construction.
  virtual void Reset() = 0;
  /// One control step. Must not throw for finite inputs; a non-finite command ends the
  /// episode with a reason.
  virtual Command Update(const Observation& observation, const Reference& reference) = 0;
  /// Short name ("px4", "ndob", ...).
  [[nodiscard]] virtual std::string name() const = 0;
  /// The flight computer is told a new payload mass [kg] (a `payload.belief` event, or an
  /// attach / release with belief=update); the controller uses it from its next Update.
  /// Returns false when the controller cannot take a belief update (the default), and the
  /// bench then rejects such events. Never called with a negative or non-finite mass.
  virtual bool SetPayloadBelief(double mass_kg) {
    (void)mass_kg;
    return false;
  }
  /// Called at most once, after construction or Reset and before the first Update: the
  /// vehicle starts at `trim`, so integrators, disturbance estimates and filters start at
  /// the values that steady flight there implies (computed from the controller's own
  /// belief and the motor speeds, as it would have estimated them), and the first Update
  /// at that point returns the trim thrust and attitude. Returns false when the controller
  /// starts cold (the default); it is then unchanged.
  virtual bool Trim(const TrimPoint& trim) {
    (void)trim;
    return false;
  }
};

}  // namespace deltabench::control
