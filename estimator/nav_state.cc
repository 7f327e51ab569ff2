#include "estimator/nav_state.h"

#include <cmath>

namespace deltabench::estimator {

Eigen::Quaterniond QuaternionExp(const Eigen::Vector3d& theta) {
  const double angle2 = theta.squaredNorm();
  double c = 0.0;  // cos(angle / 2)
  double s = 0.0;  // sin(angle / 2) / angle
  if (angle2 < 4.0e-4) {
    // h = angle / 2 < 0.01: the next terms (h^8 / 8!) are below 1e-20
    const double h2 = 0.25 * angle2;
    c = 1.0 - h2 * (1.0 / 2.0 - h2 * (1.0 / 24.0 - h2 * (1.0 / 720.0)));
    s = 0.5 * (1.0 - h2 * (1.0 / 6.0 - h2 * (1.0 / 120.0 - h2 * (1.0 / 5040.0))));
  } else {
    const double angle = std::sqrt(angle2);
    c = std::cos(0.5 * angle);
    s = std::sin(0.5 * angle) / angle;
  }
  return Eigen::Quaterniond(c, s * theta.x(), s * theta.y(), s * theta.z());
}

Eigen::Vector3d QuaternionLog(const Eigen::Quaterniond& q) {
  // q and -q are the same rotation: take the one with w >= 0 so that |theta| <= pi
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector3d u = sign * q.vec();
  const double w = sign * q.w();
  const double n = u.norm();
  if (n < 1.0e-8) {
    // atan2(n, w) / n = 1 / w to first order; the next term is n^2 / (3 w^3) < 1e-16
    return (2.0 / w) * u;
  }
  return (2.0 * std::atan2(n, w) / n) * u;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

ImuInput Interpolate(const ImuInput& a, const ImuInput& b, double t) {
  const double w = (t - a.stamp) / (b.stamp - a.stamp);
  ImuInput out;
  out.stamp = t;
  out.specific_force_B = a.specific_force_B + w * (b.specific_force_B - a.specific_force_B);
  out.omega_B = a.omega_B + w * (b.omega_B - a.omega_B);
  return out;
}

void UpdateWorldAcceleration(double gravity, NavState* state) {
  state->a_WB = state->q_WB * (state->imu.specific_force_B - state->accel_bias_B);
  state->a_WB.z() -= gravity;
}

void StrapdownStep(const ImuInput& next, double gravity, NavState* state) {
  const double dt = next.stamp - state->t;
  const Eigen::Vector3d omega_B = 0.5 * (state->imu.omega_B + next.omega_B) - state->gyro_bias_B;
  state->q_WB = state->q_WB * QuaternionExp(dt * omega_B);
  // back onto the unit sphere to first order (|q|^2 = 1 + e: scale by 1 - e / 2), which
  // keeps |q| within rounding of 1 without a square root
  const double scale = 1.5 - 0.5 * state->q_WB.squaredNorm();
  state->q_WB.coeffs() *= scale;
  const Eigen::Vector3d a0_WB = state->a_WB;
  state->imu = next;
  state->t = next.stamp;
  UpdateWorldAcceleration(gravity, state);
  // a(t) linear over the step: p gains v dt + dt^2 (a0 / 3 + a1 / 6)
  state->p_WB += dt * state->v_WB + (dt * dt) * (a0_WB / 3.0 + state->a_WB / 6.0);
  state->v_WB += (0.5 * dt) * (a0_WB + state->a_WB);
}

}  // namespace deltabench::estimator
