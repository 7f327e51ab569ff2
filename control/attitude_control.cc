#include "control/attitude_control.h"

#include <algorithm>
#include <cmath>

namespace deltabench::control {

Eigen::Vector3d LimitTilt(const Eigen::Vector3d& body_z, double max_angle) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const double cos_angle = std::clamp(body_z.dot(up), -1.0, 1.0);
  const double angle = std::min(std::acos(cos_angle), max_angle);
  Eigen::Vector3d rejection = body_z - cos_angle * up;
  if (rejection.squaredNorm() < 1e-12) return body_z;
  rejection.normalize();
  return std::cos(angle) * up + std::sin(angle) * rejection;
}

Eigen::Quaterniond BodyZToAttitude(const Eigen::Vector3d& body_z, double yaw) {
  const Eigen::Vector3d y_C(-std::sin(yaw), std::cos(yaw), 0.0);
  Eigen::Vector3d body_x = y_C.cross(body_z);
  if (body_z.z() < 0.0) body_x = -body_x;  // keep the nose forward when inverted
  if (body_x.squaredNorm() < 1e-12) body_x = Eigen::Vector3d::UnitZ();
  body_x.normalize();
  const Eigen::Vector3d body_y = body_z.cross(body_x);
  Eigen::Matrix3d R;
  R.col(0) = body_x;
  R.col(1) = body_y;
  R.col(2) = body_z;
  return Eigen::Quaterniond(R).normalized();
}

Eigen::Quaterniond CanonicalQuaternion(const Eigen::Quaterniond& q) {
  return q.w() < 0.0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

Eigen::Vector3d AttitudeRates(const Eigen::Quaterniond& q_WB, const Eigen::Quaterniond& q_sp,
                              const AttitudeGains& gains) {
  // reduced attitude: the shortest rotation from the current to the desired thrust axis
  const Eigen::Vector3d e_z = q_WB * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_z_d = q_sp * Eigen::Vector3d::UnitZ();
  const Eigen::Quaterniond q_tilt = Eigen::Quaterniond::FromTwoVectors(e_z, e_z_d);
  Eigen::Quaterniond q_red;
  if (std::abs(q_tilt.x()) > 1.0 - 1e-5 || std::abs(q_tilt.y()) > 1.0 - 1e-5) {
    q_red = q_sp;  // opposite thrust axes: full attitude control
  } else {
    q_red = q_tilt * q_WB;
  }
  // mix in the yaw error with weight yaw_weight
  const Eigen::Quaterniond q_mix = CanonicalQuaternion(q_red.conjugate() * q_sp);
  const double w = std::clamp(q_mix.w(), -1.0, 1.0);
  const double z = std::clamp(q_mix.z(), -1.0, 1.0);
  const double yaw_w = gains.yaw_weight;
  const Eigen::Quaterniond q_yaw(std::cos(yaw_w * std::acos(w)), 0.0, 0.0,
                                 std::sin(yaw_w * std::asin(z)));
  const Eigen::Quaterniond q_d = q_red * q_yaw;

  // quaternion P: error 2·vec(q_e), q_e from the current to the desired attitude
  const Eigen::Quaterniond q_e = CanonicalQuaternion(q_WB.conjugate() * q_d);
  const Eigen::Vector3d e = 2.0 * q_e.vec();
  const Eigen::Vector3d gain(gains.roll_p, gains.pitch_p, gains.yaw_p / yaw_w);
  return gain.cwiseProduct(e);
}

}  // namespace deltabench::control
