#pragma once

#include <Eigen/Core>

#include "estimator/nav_state.h"

namespace deltabench::estimator {

/// Continuous-time noise intensities of the error-state model (densities squared).
struct ProcessNoise {
  double accel{0.0};       ///< (m/s^2)^2/Hz, accelerometer white noise
  double gyro{0.0};        ///< (rad/s)^2/Hz, gyro white noise
  double accel_bias{0.0};  ///< (m/s^3)^2/Hz, accelerometer bias random walk
  double gyro_bias{0.0};   ///< (rad/s^2)^2/Hz, gyro bias random walk
};

/// The 15-state error covariance of a multiplicative (error-state) EKF. Error state, in
/// this order: dp [m, W], dv [m/s, W], dtheta [rad, B: q_true = q * exp(dtheta)],
/// db_g [rad/s, B], db_a [m/s^2, B]. Every operation keeps the matrix exactly symmetric;
/// none allocates.
class ErrorCovariance {
 public:
  using Matrix15 = Eigen::Matrix<double, 15, 15>;
  using Vector15 = Eigen::Matrix<double, 15, 1>;
  static constexpr int kPosition = 0;
  static constexpr int kVelocity = 3;
  static constexpr int kAttitude = 6;
  static constexpr int kGyroBias = 9;
  static constexpr int kAccelBias = 12;

  /// P = diag(variances).
  void SetDiagonal(const Vector15& variances);

  /// P <- F P F^T + Q over the strapdown step from `start` to `end` (one step of the
  /// delayed filter, up to prediction_period long). F is first order in the step, formed
  /// from the two end states (the velocity change gives the mean specific force, the
  /// attitude change the mean rotation), and applied block-sparse: F = I plus five 3x3
  /// blocks, two of them scalar, so F P F^T costs six 3x3-by-3x15 products and four
  /// scaled additions instead of two dense 15x15 products.
  void Predict(const NavState& start, const NavState& end, const ProcessNoise& noise,
               double gravity);

  /// Sequential fusion of a 3-dof measurement of the block at `block` (H = [0 .. I .. 0])
  /// with residual `residual` (measurement minus nominal prediction) and noise variance
  /// `variance` per axis. The error-state estimate `dx` accumulates over the measurements
  /// of one epoch. Returns the normalised innovation squared.
  double Fuse(int block, const Eigen::Vector3d& residual, double variance, Vector15* dx);

  /// Covariance part of the error reset after dtheta was injected into the attitude:
  /// P <- G P G^T with G = I - [dtheta / 2]x on the attitude block.
  void ResetAttitude(const Eigen::Vector3d& dtheta);

  /// Whether every variance is finite and >= 0.
  [[nodiscard]] bool Healthy() const;

  [[nodiscard]] const Matrix15& matrix() const { return P_; }
  [[nodiscard]] Vector15 diagonal() const { return P_.diagonal(); }

 private:
  // upper triangle := lower triangle (exact symmetry after rounding)
  void MirrorLower();

  Matrix15 P_{Matrix15::Identity()};
};

}  // namespace deltabench::estimator
