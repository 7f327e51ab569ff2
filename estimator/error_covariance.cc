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

  // the non-identity blocks of F (rows: error at the end; columns: error at the start)
  const Eigen::Matrix3d A_vth = -Skew(dv_W) * R0;         // dv <- dtheta
  const Eigen::Matrix3d A_vba = (-0.5 * dt) * (R0 + R1);  // dv <- db_a
  const Eigen::Matrix3d A_vbg = (-0.5 * dt) * A_vth;      // dv <- db_g (through dtheta)
  const Eigen::Matrix3d F_thth = R1.transpose() * R0;     // dtheta transported over the step
  const Eigen::Matrix3d F_thbg = (-0.5 * dt) * (Eigen::Matrix3d::Identity() + F_thth);
  const Eigen::Matrix3d A_pth = (0.5 * dt) * A_vth;
  const Eigen::Matrix3d A_pba = (0.5 * dt) * A_vba;
  const Eigen::Matrix3d A_pbg = (dt / 3.0) * A_vbg;

  // M = F P, by block rows (the bias rows of F are identity rows)
  Matrix15 M;
  M.middleRows<3>(kPosition) = P_.middleRows<3>(kPosition) + dt * P_.middleRows<3>(kVelocity) +
                               A_pth * P_.middleRows<3>(kAttitude) +
                               A_pbg * P_.middleRows<3>(kGyroBias) +
                               A_pba * P_.middleRows<3>(kAccelBias);
  M.middleRows<3>(kVelocity) = P_.middleRows<3>(kVelocity) + A_vth * P_.middleRows<3>(kAttitude) +
                               A_vbg * P_.middleRows<3>(kGyroBias) +
                               A_vba * P_.middleRows<3>(kAccelBias);
  M.middleRows<3>(kAttitude) =
      F_thth * P_.middleRows<3>(kAttitude) + F_thbg * P_.middleRows<3>(kGyroBias);
  M.middleRows<6>(kGyroBias) = P_.middleRows<6>(kGyroBias);

  // P = M F^T, by block columns
  P_.middleCols<3>(kPosition) = M.middleCols<3>(kPosition) + dt * M.middleCols<3>(kVelocity) +
                                M.middleCols<3>(kAttitude) * A_pth.transpose() +
                                M.middleCols<3>(kGyroBias) * A_pbg.transpose() +
                                M.middleCols<3>(kAccelBias) * A_pba.transpose();
  P_.middleCols<3>(kVelocity) = M.middleCols<3>(kVelocity) +
                                M.middleCols<3>(kAttitude) * A_vth.transpose() +
                                M.middleCols<3>(kGyroBias) * A_vbg.transpose() +
                                M.middleCols<3>(kAccelBias) * A_vba.transpose();
  P_.middleCols<3>(kAttitude) = M.middleCols<3>(kAttitude) * F_thth.transpose() +
                                M.middleCols<3>(kGyroBias) * F_thbg.transpose();
  P_.middleCols<6>(kGyroBias) = M.middleCols<6>(kGyroBias);
  Symmetrize();

  // Q: white accelerometer noise integrated once (velocity) and twice (position), the
  // gyro noise into the attitude, the random walks into the biases
  const double qa = noise.accel * dt;
  for (int i = 0; i < 3; ++i) {
    P_(kPosition + i, kPosition + i) += qa * dt * dt / 3.0;
    P_(kPosition + i, kVelocity + i) += qa * dt / 2.0;
    P_(kVelocity + i, kPosition + i) += qa * dt / 2.0;
    P_(kVelocity + i, kVelocity + i) += qa;
    P_(kAttitude + i, kAttitude + i) += noise.gyro * dt;
    P_(kGyroBias + i, kGyroBias + i) += noise.gyro_bias * dt;
    P_(kAccelBias + i, kAccelBias + i) += noise.accel_bias * dt;
  }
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
  // P - K S K^T = P - K (P H^T)^T: symmetric by construction, made exactly so below
  P_.noalias() -= K * PHt.transpose();
  Symmetrize();
  return innovation.dot(S_inv * innovation);
}

void ErrorCovariance::ResetAttitude(const Eigen::Vector3d& dtheta) {
  const Eigen::Matrix3d G = Eigen::Matrix3d::Identity() - 0.5 * Skew(dtheta);
  const Eigen::Matrix<double, 3, 15> rows = G * P_.middleRows<3>(kAttitude);
  P_.middleRows<3>(kAttitude) = rows;
  const Eigen::Matrix<double, 15, 3> cols = P_.middleCols<3>(kAttitude) * G.transpose();
  P_.middleCols<3>(kAttitude) = cols;
  Symmetrize();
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

void ErrorCovariance::Symmetrize() {
  for (int j = 1; j < 15; ++j) {
    for (int i = 0; i < j; ++i) {
      const double mean = 0.5 * (P_(i, j) + P_(j, i));
      P_(i, j) = mean;
      P_(j, i) = mean;
    }
  }
}

}  // namespace deltabench::estimator
