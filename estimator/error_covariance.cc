#include "estimator/error_covariance.h"

#include <cmath>

namespace deltabench::estimator {

void ErrorCovariance::SetDiagonal(const Vector15& variances) {
  P_.setZero();
  P_.diagonal() = variances;
}

void ErrorCovariance::Predict(const NavState& start, const NavState& end, const ProcessNoise& noise,
                              double gravity) {
  const double dt = end.t - start.t;
  const Eigen::Matrix3d R0 = start.q_WB.toRotationMatrix();
  const Eigen::Matrix3d R1 = end.q_WB.toRotationMatrix();
  // the integral of R (f - b_a) over the step, in W: dv + g z dt
  Eigen::Vector3d dv_W = end.v_WB - start.v_WB;
  dv_W.z() += gravity * dt;

  // F = I plus five blocks, first order in the step (rows: error at the end; columns:
  // error at the start); the dt^2 couplings (dp <- dtheta, db_a; dv <- db_g) build up
  // over the steps through dv and dtheta instead
  const Eigen::Matrix3d F_vth = -Skew(dv_W) * R0;         // dv <- dtheta
  const Eigen::Matrix3d F_vba = (-0.5 * dt) * (R0 + R1);  // dv <- db_a
  const Eigen::Matrix3d F_thth = R1.transpose() * R0;     // dtheta carried over the step
  // dp <- dv is dt I, dtheta <- db_g is -dt I

  // P <- F P, by block rows, in place: each row block reads only row blocks not yet
  // updated (the bias rows of F are identity rows)
  P_.middleRows<3>(kPosition) += dt * P_.middleRows<3>(kVelocity);
  P_.middleRows<3>(kVelocity).noalias() += F_vth * P_.middleRows<3>(kAttitude);
  P_.middleRows<3>(kVelocity).noalias() += F_vba * P_.middleRows<3>(kAccelBias);
  P_.middleRows<3>(kAttitude) = F_thth * P_.middleRows<3>(kAttitude);  // via a temporary
  P_.middleRows<3>(kAttitude) -= dt * P_.middleRows<3>(kGyroBias);

  // P <- P F^T, by block columns, in the same way
  P_.middleCols<3>(kPosition) += dt * P_.middleCols<3>(kVelocity);
  P_.middleCols<3>(kVelocity).noalias() += P_.middleCols<3>(kAttitude) * F_vth.transpose();
  P_.middleCols<3>(kVelocity).noalias() += P_.middleCols<3>(kAccelBias) * F_vba.transpose();
  P_.middleCols<3>(kAttitude) = P_.middleCols<3>(kAttitude) * F_thth.transpose();
  P_.middleCols<3>(kAttitude) -= dt * P_.middleCols<3>(kGyroBias);

  // Q: white accelerometer noise integrated once (velocity) and twice (position), the
  // gyro noise into the attitude, the random walks into the biases
  const double qa = noise.accel * dt;
  for (int i = 0; i < 3; ++i) {
    P_(kPosition + i, kPosition + i) += qa * dt * dt / 3.0;
    P_(kVelocity + i, kPosition + i) += qa * dt / 2.0;
    P_(kVelocity + i, kVelocity + i) += qa;
    P_(kAttitude + i, kAttitude + i) += noise.gyro * dt;
    P_(kGyroBias + i, kGyroBias + i) += noise.gyro_bias * dt;
    P_(kAccelBias + i, kAccelBias + i) += noise.accel_bias * dt;
  }
  MirrorLower();
}

double ErrorCovariance::Fuse(int block, const Eigen::Vector3d& residual, double variance,
                             Vector15* dx) {
  // innovation of this measurement after the earlier ones of the epoch
  const Eigen::Vector3d innovation = residual - dx->segment<3>(block);
  Eigen::Matrix3d S = P_.block<3, 3>(block, block);
  S.diagonal().array() += variance;
  const Eigen::Matrix3d S_inv = S.inverse();
  const Eigen::Matrix<double, 15, 3> PHt = P_.middleCols<3>(block);
  const Eigen::Matrix<double, 15, 3> K = PHt * S_inv;
  *dx += K * innovation;
  // P - K S K^T = P - K (P H^T)^T, symmetric: the lower triangle, then mirrored (a plain
  // loop: half the work of the full product, and faster than Eigen's at this size)
  for (int j = 0; j < 15; ++j) {
    const double h0 = PHt(j, 0);
    const double h1 = PHt(j, 1);
    const double h2 = PHt(j, 2);
    for (int i = j; i < 15; ++i) {
      P_(i, j) -= K(i, 0) * h0 + K(i, 1) * h1 + K(i, 2) * h2;
    }
  }
  MirrorLower();
  return innovation.dot(S_inv * innovation);
}

void ErrorCovariance::ResetAttitude(const Eigen::Vector3d& dtheta) {
  const Eigen::Matrix3d G = Eigen::Matrix3d::Identity() - 0.5 * Skew(dtheta);
  const Eigen::Matrix<double, 3, 15> rows = G * P_.middleRows<3>(kAttitude);
  P_.middleRows<3>(kAttitude) = rows;
  const Eigen::Matrix<double, 15, 3> cols = P_.middleCols<3>(kAttitude) * G.transpose();
  P_.middleCols<3>(kAttitude) = cols;
  MirrorLower();
}

bool ErrorCovariance::Healthy() const {
  for (int i = 0; i < 15; ++i) {
    const double variance = P_(i, i);
    if (!std::isfinite(variance) || variance < 0.0) {
      return false;
    }
  }
  return P_.allFinite();
}

void ErrorCovariance::MirrorLower() {
  for (int j = 1; j < 15; ++j) {
    for (int i = 0; i < j; ++i) {
      P_(i, j) = P_(j, i);
    }
  }
}

}  // namespace deltabench::estimator
