#include "physics/aero_drag.h"

#include <algorithm>
#include <cmath>

namespace deltabench::physics {

Eigen::Vector3d RotorDrag(const Eigen::Vector3d& v_air_W, const Eigen::Matrix3d& R_WB,
                          const Eigen::Vector3d& drag, double mass, double omega,
                          double omega_hover) {
  const double scale = 0.25 * mass * omega / omega_hover;
  return -scale * (R_WB * drag.asDiagonal() * R_WB.transpose() * v_air_W);
}

Eigen::Vector3d QuadraticDrag(const Eigen::Vector3d& v_air_W, double c) {
  return -c * v_air_W.norm() * v_air_W;
}

Eigen::Vector3d CylinderCrossflowDrag(const Eigen::Vector3d& v_air_W, const Eigen::Vector3d& axis_W,
                                      double diameter, double length, double rho, double cd) {
  const Eigen::Vector3d v_n = v_air_W - v_air_W.dot(axis_W) * axis_W;
  return -0.5 * rho * cd * diameter * length * v_n.norm() * v_n;
}

double DiscProjectedArea(double radius, double thickness, const Eigen::Vector3d& n_W,
                         const Eigen::Vector3d& u_W) {
  const double c = std::min(1.0, std::abs(n_W.dot(u_W)));
  return M_PI * radius * radius * c + 2.0 * radius * thickness * std::sqrt(1.0 - c * c);
}

double PayloadProjectedArea(const payloads::PayloadSpec& spec, const Eigen::Vector3d& u_local) {
  switch (spec.shape) {
    case payloads::Shape::kBox: {
      const Eigen::Vector3d& s = spec.box_size;
      const Eigen::Vector3d faces{s.y() * s.z(), s.x() * s.z(), s.x() * s.y()};
      return u_local.cwiseAbs().dot(faces);
    }
    case payloads::Shape::kCylinder: {
      const double c = std::min(1.0, std::abs(u_local.z()));
      return M_PI * spec.radius * spec.radius * c +
             2.0 * spec.radius * spec.height * std::sqrt(1.0 - c * c);
    }
    case payloads::Shape::kSphere:
    case payloads::Shape::kGiven:
      break;
  }
  return M_PI * spec.radius * spec.radius;
}

Eigen::Vector3d BluffDrag(const Eigen::Vector3d& v_air_W, double area, double rho, double cd) {
  return -0.5 * rho * cd * area * v_air_W.norm() * v_air_W;
}

}  // namespace deltabench::physics
