#pragma once

#include <Eigen/Core>
#include <string>

namespace deltabench::payloads {

/// Shape used to derive the inertia of a payload.
enum class Shape { kSphere, kBox, kCylinder, kGiven };

/// What the payload is (truth). physics/ turns this into a rigid body fixed to the moving
/// platform; the controller's belief of it is configured separately.
struct PayloadSpec {
  double mass{0.0};                                       ///< kg (0: no payload)
  Eigen::Vector3d com_offset{0.0, 0.0, -0.02};            ///< m, from platform centre, frame A
  Shape shape{Shape::kSphere};
  double radius{0.02};                                    ///< m, sphere/cylinder
  Eigen::Vector3d box_size{0.04, 0.04, 0.04};             ///< m, full edge lengths
  double height{0.04};                                    ///< m, cylinder (along z)
  Eigen::Vector3d inertia_diag{Eigen::Vector3d::Zero()};  ///< kg m^2, for kGiven
};

/// Principal moments of inertia [kg m^2] about the payload's centre of mass.
Eigen::Vector3d PrincipalInertia(const PayloadSpec& spec);

/// Throws std::invalid_argument naming the field if the spec is not physical.
void Validate(const PayloadSpec& spec);

Shape ParseShape(const std::string& name);        ///< "sphere" | "box" | "cylinder" | "given"
std::string ShapeName(Shape shape);

}  // namespace deltabench::payloads
