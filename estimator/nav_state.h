#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/state_estimator.h"

namespace deltabench::estimator {

/// Nominal navigation state of a strapdown filter at time `t`, with the IMU signal at
/// that time (the IMU is modelled as the piecewise-linear interpolation of its point
/// samples, so `imu` is a sample or an interpolation between two).
struct NavState {
  double t{0.0};                                            ///< s
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m, world
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};            ///< m/s, world
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body -> world, unit
  Eigen::Vector3d gyro_bias_B{Eigen::Vector3d::Zero()};     ///< rad/s
  Eigen::Vector3d accel_bias_B{Eigen::Vector3d::Zero()};    ///< m/s^2
  ImuInput imu;  ///< the IMU signal at t (its stamp equals t)
  /// m/s^2, world acceleration at t implied by imu and the biases: R_WB (f_B - b_a) - g z_W.
  /// Kept so that each step rotates one specific force, not two.
  Eigen::Vector3d a_WB{Eigen::Vector3d::Zero()};
};

/// exp of a rotation vector [rad] as a unit quaternion (series below 0.02 rad, exact to
/// rounding there; sin/cos above).
[[nodiscard]] Eigen::Quaterniond QuaternionExp(const Eigen::Vector3d& theta);
/// log of a unit quaternion: the rotation vector [rad] with |theta| <= pi.
[[nodiscard]] Eigen::Vector3d QuaternionLog(const Eigen::Quaterniond& q);
/// [v]x, the cross-product matrix.
[[nodiscard]] Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

/// The IMU signal at `t` on the line through samples `a` and `b` (a.stamp < b.stamp).
[[nodiscard]] ImuInput Interpolate(const ImuInput& a, const ImuInput& b, double t);

/// Recomputes state->a_WB from state->imu, the attitude and the biases.
void UpdateWorldAcceleration(double gravity, NavState* state);

/// One strapdown step from state->t to next.stamp (> state->t), trapezoidal in the body
/// rates and in the world acceleration (second order in the step): the attitude turns by
/// the mean bias-corrected rate, velocity integrates the mean world acceleration and
/// position the linear acceleration profile exactly. Biases are held.
void StrapdownStep(const ImuInput& next, double gravity, NavState* state);

}  // namespace deltabench::estimator
