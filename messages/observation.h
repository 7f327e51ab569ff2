#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "messages/state_estimate.h"

namespace deltabench::messages {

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
  StateEstimate estimate;

  // motion capture as delivered (pose with latency; velocity by the mocap system's
  // differentiation)
  double mocap_stamp{-1.0};                                 ///< s, time of the pose
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body -> world
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};            ///< m/s, world

  // IMU (body frame)
  double imu_stamp{-1.0};                            ///< s
  Eigen::Vector3d specific_force_B{0.0, 0.0, 9.81};  ///< m/s^2, a - g in B (with bias)
  Eigen::Vector3d omega_B{Eigen::Vector3d::Zero()};  ///< rad/s, gyro (with bias)

  // servo encoders
  double servo_stamp{-1.0};                              ///< s
  Eigen::Vector3d servo_q{Eigen::Vector3d::Zero()};      ///< rad, quantised
  Eigen::Vector3d servo_q_dot{Eigen::Vector3d::Zero()};  ///< rad/s, quantised

  // what the flight computer knows of the motors (its own last command)
  Eigen::Vector4d motor_command{Eigen::Vector4d::Zero()};  ///< rad/s
};

}  // namespace deltabench::messages
