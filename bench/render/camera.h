#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace deltabench::render {

/// A perspective pin-hole camera in world frame W (ENU, z up, metres).
///
/// Pixel convention of Project: x to the right, y down, (0, 0) the top-left corner of the
/// top-left pixel, so the centre of pixel (i, j) is (i + 0.5, j + 0.5).
class Camera {
 public:
  enum class Preset { kChase, kSide, kTop, kEffector };

  /// Looking from (2, -2, 1.8) at (0, 0, 1).
  Camera();
  /// Throws std::invalid_argument if eye == target or the view is parallel to `up`.
  Camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
         const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ(), double fov_y_deg = 40.0);

  /// Free orbit: the eye at `distance` [m] from `target`, azimuth `yaw` [rad] about +z
  /// from +x, elevation `pitch` [rad] above the horizontal (clamped to ±89°).
  static Camera Orbit(double yaw, double pitch, double distance, const Eigen::Vector3d& target);
  /// Behind and above the vehicle at p_WB [m] with heading `yaw` [rad].
  static Camera Chase(const Eigen::Vector3d& p_WB, double yaw);
  /// From the vehicle's right-hand side (-y of the heading), level, looking at p_WB.
  static Camera Side(const Eigen::Vector3d& p_WB, double yaw);
  /// Straight down on p_WB from `height` [m] above it, the heading pointing up in the image.
  static Camera Top(const Eigen::Vector3d& p_WB, double yaw, double height = 2.5);
  /// Close-up of the end-effector at p_WE [m], from the front-right of heading `yaw`.
  static Camera Effector(const Eigen::Vector3d& p_WE, double yaw);
  /// The preset for a vehicle at p_WB with heading yaw and end-effector p_WE.
  static Camera FromPreset(Preset preset, const Eigen::Vector3d& p_WB, double yaw,
                           const Eigen::Vector3d& p_WE);
  /// "chase" | "side" | "top" | "effector"; throws std::invalid_argument otherwise.
  static Preset ParsePreset(const std::string& name);
  static std::string PresetName(Preset preset);

  /// World -> camera (OpenGL convention: camera looks along -z, y up).
  [[nodiscard]] Eigen::Matrix4d View() const;
  /// Camera -> clip space for the given aspect ratio (width / height).
  [[nodiscard]] Eigen::Matrix4d Projection(double aspect) const;
  /// Pixel position of world point p_W in a width x height image (see class comment).
  /// Points behind the camera give NaN.
  [[nodiscard]] Eigen::Vector2d Project(const Eigen::Vector3d& p_W, int width, int height) const;

  [[nodiscard]] const Eigen::Vector3d& eye() const { return eye_; }
  [[nodiscard]] const Eigen::Vector3d& target() const { return target_; }
  [[nodiscard]] double far_clip() const { return far_; }

 private:
  Eigen::Vector3d eye_;
  Eigen::Vector3d target_;
  Eigen::Vector3d up_;
  double fov_y_deg_;
  double near_{0.02};  ///< m
  double far_{60.0};   ///< m
};

/// Heading [rad] of the attitude q (rotation of the body x axis about world z).
[[nodiscard]] double Yaw(const Eigen::Quaterniond& q);

/// World -> view transform of an eye at `eye` looking at `target` with `up` roughly up
/// (OpenGL convention: the view looks along -z).
[[nodiscard]] Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                     const Eigen::Vector3d& up);

}  // namespace deltabench::render
