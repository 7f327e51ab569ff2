#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace deltabench::render {

/// One solid in the scene, in world frame W (ENU, z up, metres).
///
/// Shapes are centred on p_W and oriented by q_W (body -> world):
/// - kBox: full edge lengths `size` along the body's x, y, z.
/// - kCylinder: radius size.x(), length size.y() along the body's z axis.
/// - kSphere: radius size.x().
/// - kCapsule: radius size.x(), distance size.y() between the centres of the two
///   hemispherical caps, along the body's z axis (total length size.y() + 2 size.x()).
/// Colours are sRGB in [0, 1].
struct SceneBody {
  enum class Kind { kBox, kCylinder, kSphere, kCapsule };
  Kind kind{Kind::kBox};
  Eigen::Vector3d size{0.1, 0.1, 0.1};                     ///< m, see above
  Eigen::Vector3f colour{0.7f, 0.7f, 0.7f};                ///< sRGB
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};            ///< m, centre
  Eigen::Quaterniond q_W{Eigen::Quaterniond::Identity()};  ///< body -> world
  float opacity{1.0f};   ///< 1 opaque; below 1 drawn blended after the opaque bodies
  float specular{0.3f};  ///< strength of the Blinn-Phong highlight (0: matte)
};

/// A line through world points, drawn with a constant width in pixels.
struct Polyline {
  std::vector<Eigen::Vector3d> points_W;     ///< m, world frame
  Eigen::Vector3f colour{0.1f, 0.1f, 0.1f};  ///< sRGB
  bool dashed{false};                        ///< dashed (reference) or solid (actual)
  float width_px{2.0f};      ///< px at an image height of 720 px (scaled with the height)
  double dash_length{0.05};  ///< m, one dash plus one gap, world length
};

/// An arrow from `origin_W` along the local wind `wind_W`.
struct WindArrow {
  Eigen::Vector3d origin_W{Eigen::Vector3d::Zero()};  ///< m, tail of the arrow
  Eigen::Vector3d wind_W{Eigen::Vector3d::Zero()};    ///< m/s, the wind there
  double metres_per_mps{0.06};                        ///< m of arrow per m/s of wind
  double max_length{0.8};                             ///< m, longest arrow drawn
  Eigen::Vector3f colour{0.10f, 0.62f, 0.55f};        ///< sRGB
};

/// A flat-shaded (unlit) sphere: its pixels take exactly `colour` (tests use this).
struct Marker {
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< m
  double radius{0.01};                           ///< m
  Eigen::Vector3f colour{1.0f, 0.0f, 1.0f};      ///< sRGB, written unchanged
};

/// Everything one frame shows. The renderer knows nothing of the physics; see
/// SceneBuilder for a vehicle.
struct Scene {
  std::vector<SceneBody> bodies;
  std::vector<Polyline> lines;
  std::optional<WindArrow> wind;
  std::vector<Marker> markers;
  std::vector<std::string> overlay;  ///< text lines, top-left (printable ASCII; others '?')
  bool ground{true};                 ///< ground plane with a grid at z = ground_z
  double ground_z{0.0};              ///< m
  double grid_spacing{0.25};         ///< m, minor grid lines (every 4th is a major line)
};

}  // namespace deltabench::render
