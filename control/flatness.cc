#include "control/flatness.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include "common/number_text.h"

namespace deltabench::control {
namespace {

const FlatnessConfig& Validated(const FlatnessConfig& config) {
  ValidateFlatnessConfig(config);
  return config;
}

}  // namespace

void ValidateFlatnessConfig(const FlatnessConfig& config, const std::string& key) {
  if (!(std::isfinite(config.mass) && config.mass > 0.0)) {
    throw std::invalid_argument(key + ".mass must be > 0 kg (got " + FormatShort(config.mass) +
                                ")");
  }
  if (!(std::isfinite(config.gravity) && config.gravity >= 0.0)) {
    throw std::invalid_argument(key + ".gravity must be >= 0 m/s^2 (got " +
                                FormatShort(config.gravity) + ")");
  }
  for (int i = 0; i < 3; ++i) {
    const double d = config.rotor_drag(i);
    if (!(std::isfinite(d) && d >= 0.0)) {
      throw std::invalid_argument(key + ".rotor_drag[" + std::to_string(i) +
                                  "] must be >= 0 1/s (got " + FormatShort(d) + ")");
    }
  }
  if (!(std::isfinite(config.degenerate_threshold) && config.degenerate_threshold > 0.0)) {
    throw std::invalid_argument(key + ".degenerate_threshold must be > 0 m/s^2 (got " +
                                FormatShort(config.degenerate_threshold) + ")");
  }
}

FlatnessMap::FlatnessMap(const FlatnessConfig& config) : config_(Validated(config)) {}

void FlatnessMap::Reset() {
  last_R_WB_.setIdentity();
  has_last_ = false;
}

FlatnessOutput FlatnessMap::Compute(const FlatnessInput& in) {
  const double dx = config_.rotor_drag.x();
  const double dy = config_.rotor_drag.y();
  const double dz = config_.rotor_drag.z();
  const double eps = config_.degenerate_threshold;
  const Eigen::Vector3d& a = in.acceleration;
  const Eigen::Vector3d& j = in.jerk;
  const Eigen::Vector3d& v = in.velocity;
  const Eigen::Vector3d v_dot = in.velocity_rate ? *in.velocity_rate : a;
  const Eigen::Vector3d thrust_dir = a + config_.gravity * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d alpha = thrust_dir + dx * v;
  const Eigen::Vector3d beta = thrust_dir + dy * v;
  const Eigen::Vector3d gamma = thrust_dir + dz * v;
  const Eigen::Vector3d x_C(std::cos(in.yaw), std::sin(in.yaw), 0.0);
  const Eigen::Vector3d y_C(-std::sin(in.yaw), std::cos(in.yaw), 0.0);

  FlatnessOutput out;
  // attitude: x_B _|_ alpha and y_C, y_B _|_ beta and x_B
  Eigen::Vector3d x_B = y_C.cross(alpha);
  Eigen::Vector3d y_B;
  bool regular = x_B.norm() >= eps;
  if (regular) {
    x_B.normalize();
    y_B = beta.cross(x_B);
    regular = y_B.norm() >= eps;
    if (regular) y_B.normalize();
  }
  if (!regular) {
    // thrust direction undefined: keep the last z_B, turn it to the commanded heading
    out.degenerate = true;
    const Eigen::Vector3d z_keep =
        has_last_ ? Eigen::Vector3d(last_R_WB_.col(2)) : Eigen::Vector3d::UnitZ();
    x_B = y_C.cross(z_keep);
    if (x_B.norm() >= eps) {
      x_B.normalize();
      y_B = z_keep.cross(x_B);
    } else {
      x_B = last_R_WB_.col(0);
      y_B = last_R_WB_.col(1);
    }
  }
  const Eigen::Vector3d z_B = x_B.cross(y_B);
  out.R_WB.col(0) = x_B;
  out.R_WB.col(1) = y_B;
  out.R_WB.col(2) = z_B;
  out.collective = z_B.dot(gamma);
  out.thrust = config_.mass * out.collective;

  // body rates from the differentiated constraints (1), (3), then (2)
  const double a11 = -z_B.dot(alpha);
  const double a12 = y_B.dot(alpha);
  const double r1 = -x_B.dot(j + dx * v_dot);
  const double a31 = -z_B.dot(y_C);
  const double a32 = y_B.dot(y_C);
  const double r3 = in.yaw_rate * x_B.dot(x_C);
  const double det = a11 * a32 - a12 * a31;
  const double zb_beta = z_B.dot(beta);
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  if (regular && std::abs(det) >= eps && std::abs(zb_beta) >= eps) {
    w.y() = (r1 * a32 - a12 * r3) / det;
    w.z() = (a11 * r3 - a31 * r1) / det;
    w.x() = (-y_B.dot(j + dy * v_dot) + x_B.dot(beta) * w.z()) / zb_beta;
  } else {
    out.degenerate = true;
    w.z() = std::abs(a32) >= eps ? r3 / a32 : in.yaw_rate;
  }
  out.body_rates = w;
  out.collective_rate = z_B.dot(j + dz * v_dot) + w.y() * x_B.dot(gamma) - w.x() * y_B.dot(gamma);

  if (!out.degenerate) {
    last_R_WB_ = out.R_WB;
    has_last_ = true;
  }
  return out;
}

}  // namespace deltabench::control
