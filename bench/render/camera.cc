#include "bench/render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include "common/constants.h"

namespace deltabench::render {

namespace {

Eigen::Vector3d Heading(double yaw) { return {std::cos(yaw), std::sin(yaw), 0.0}; }

}  // namespace

Camera::Camera() : Camera({2.0, -2.0, 1.8}, {0.0, 0.0, 1.0}) {}

Camera::Camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
               double fov_y_deg)
    : eye_(eye), target_(target), up_(up), fov_y_deg_(fov_y_deg) {
  const Eigen::Vector3d forward = target - eye;
  if (forward.norm() < 1e-9) throw std::invalid_argument("camera: eye equals target");
  if (up.norm() < 1e-9 || forward.normalized().cross(up.normalized()).norm() < 1e-6) {
    throw std::invalid_argument("camera: view direction parallel to the up vector");
  }
  if (!(fov_y_deg > 1.0 && fov_y_deg < 170.0)) {
    throw std::invalid_argument("camera: fov_y_deg must lie in (1, 170)");
  }
}

Camera Camera::Orbit(double yaw, double pitch, double distance, const Eigen::Vector3d& target) {
  const double limit = 89.0 * kPi / 180.0;
  const double el = std::clamp(pitch, -limit, limit);
  const Eigen::Vector3d dir{std::cos(el) * std::cos(yaw), std::cos(el) * std::sin(yaw),
                            std::sin(el)};
  return Camera(target + distance * dir, target);
}

Camera Camera::Chase(const Eigen::Vector3d& p_WB, double yaw) {
  // behind, a little to the right and above
  return Orbit(yaw + kPi + 0.5, 0.36, 1.0, p_WB + Eigen::Vector3d(0.0, 0.0, -0.09));
}

Camera Camera::Side(const Eigen::Vector3d& p_WB, double yaw) {
  const Eigen::Vector3d target = p_WB + Eigen::Vector3d(0.0, 0.0, -0.12);
  const Eigen::Vector3d right{std::sin(yaw), -std::cos(yaw), 0.0};
  return Camera(target + 1.0 * right + Eigen::Vector3d(0.0, 0.0, 0.05), target);
}

Camera Camera::Top(const Eigen::Vector3d& p_WB, double yaw, double height) {
  return Camera(p_WB + Eigen::Vector3d(0.0, 0.0, height), p_WB, Heading(yaw));
}

Camera Camera::Effector(const Eigen::Vector3d& p_WE, double yaw) {
  return Orbit(yaw - 0.6, 0.25, 0.45, p_WE + Eigen::Vector3d(0.0, 0.0, 0.04));
}

Camera Camera::FromPreset(Preset preset, const Eigen::Vector3d& p_WB, double yaw,
                          const Eigen::Vector3d& p_WE) {
  switch (preset) {
    case Preset::kChase:
      return Chase(p_WB, yaw);
    case Preset::kSide:
      return Side(p_WB, yaw);
    case Preset::kTop:
      return Top(p_WB, yaw);
    case Preset::kEffector:
      return Effector(p_WE, yaw);
  }
  throw std::invalid_argument("camera: unknown preset");
}

Camera::Preset Camera::ParsePreset(const std::string& name) {
  if (name == "chase") return Preset::kChase;
  if (name == "side") return Preset::kSide;
  if (name == "top") return Preset::kTop;
  if (name == "effector") return Preset::kEffector;
  throw std::invalid_argument("camera: unknown preset '" + name +
                              "' (expected chase, side, top or effector)");
}

std::string Camera::PresetName(Preset preset) {
  switch (preset) {
    case Preset::kChase:
      return "chase";
    case Preset::kSide:
      return "side";
    case Preset::kTop:
      return "top";
    case Preset::kEffector:
      return "effector";
  }
  return "unknown";
}

double Yaw(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = s.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -s.dot(eye);
  view(1, 3) = -u.dot(eye);
  view(2, 3) = f.dot(eye);
  return view;
}

Eigen::Matrix4d Camera::View() const { return LookAt(eye_, target_, up_); }

Eigen::Matrix4d Camera::Projection(double aspect) const {
  const double t = 1.0 / std::tan(0.5 * fov_y_deg_ * kPi / 180.0);
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = t / aspect;
  proj(1, 1) = t;
  proj(2, 2) = -(far_ + near_) / (far_ - near_);
  proj(2, 3) = -2.0 * far_ * near_ / (far_ - near_);
  proj(3, 2) = -1.0;
  return proj;
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& p_W, int width, int height) const {
  const double aspect = static_cast<double>(width) / static_cast<double>(height);
  const Eigen::Vector4d clip = Projection(aspect) * View() * p_W.homogeneous();
  if (clip.w() <= 0.0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  const double x_ndc = clip.x() / clip.w();
  const double y_ndc = clip.y() / clip.w();
  return {0.5 * (x_ndc + 1.0) * width, 0.5 * (1.0 - y_ndc) * height};
}

}  // namespace deltabench::render
