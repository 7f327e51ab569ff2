#pragma once

#include <Eigen/Core>
#include <string>

#include "common/enum_names.h"
#include "common/param_spec.h"

namespace deltabench::payloads {

/// Shape used to derive the inertia of a payload.
enum class Shape { kSphere, kBox, kCylinder, kGiven };

/// How the payload hangs from the moving platform.
enum class Attachment {
  kRigid,  ///< fixed to the platform at com_offset
  kCable,  ///< suspended on a cable of cable_length below cable_anchor
};

/// How a cable is modelled (the swing is physics in both).
enum class CableModel {
  /// A massless rigid rod: a ball joint at the anchor, the payload rigidly fixed to the rod's
  /// lower end at its centre of mass (a compound pendulum of length cable_length).
  kRigidLink,
  /// A massless stiff spring-damper along the line anchor -> payload centre of mass that can
  /// only pull (tension = max(0, k (d - L) + c d')); the payload is a point-mass pendulum.
  kSpringDamper,
};

/// What the payload is (truth). physics/ turns this into a rigid body fixed to the moving
/// platform or hanging on a cable; the controller's belief of it is configured separately
/// (and changes only through events). When and how it is attached or released is an
/// episode's events (bench/events.h), not part of the spec.
struct PayloadSpec {
  double mass{0.0};                                       ///< kg (0: no payload)
  Eigen::Vector3d com_offset{0.0, 0.0, -0.02};            ///< m, from platform centre, frame A
  Shape shape{Shape::kSphere};
  double radius{0.02};                                    ///< m, sphere/cylinder
  Eigen::Vector3d box_size{0.04, 0.04, 0.04};             ///< m, full edge lengths
  double height{0.04};                                    ///< m, cylinder (along z)
  Eigen::Vector3d inertia_diag{Eigen::Vector3d::Zero()};  ///< kg m^2, for kGiven
  Attachment attachment{Attachment::kRigid};
  /// m, frame A, the cable's top point from the platform centre (kCable; com_offset is then
  /// unused). Without an arm, from the arm mount point (frame A origin).
  Eigen::Vector3d cable_anchor{Eigen::Vector3d::Zero()};
  /// m, anchor to the payload's centre of mass (kCable; the rest length for kSpringDamper).
  /// At attach the payload hangs this far straight below the anchor (along -z_W).
  double cable_length{0.3};
  CableModel cable_model{CableModel::kRigidLink};
  double cable_stiffness{2000.0};  ///< N/m, kSpringDamper
  double cable_damping{2.0};       ///< N s/m, kSpringDamper (axial)
};

/// Principal moments of inertia [kg m^2] about the payload's centre of mass.
Eigen::Vector3d PrincipalInertia(const PayloadSpec& spec);

/// The lightest payload a spec may have [kg] (besides 0, none): lighter bodies have no
/// usable inertia (a denormal mass gives 0 kg m^2).
inline constexpr double kMinPayloadMass = 1e-6;  // the messages say 1e-06 kg

/// The payload's keys (payload.mass, payload.shape, ...), each with its unit, range and help
/// (common/param_spec.h): the one place they are declared.
const params::SpecList<PayloadSpec>& Specs();

/// Throws std::invalid_argument naming the key if the spec is not physical: a value outside
/// its key's range (Specs), a mass that is neither 0 nor at least kMinPayloadMass, a given
/// inertia that is not positive or breaks the triangle inequality.
void Validate(const PayloadSpec& spec);
/// What Validate checks beyond each key's range (the mass, a given inertia), for a caller
/// that has checked the keys already (physics::ValidateVehicleConfig, whose list holds them).
void ValidateAcrossKeys(const PayloadSpec& spec);

inline constexpr EnumNames<Shape, 4> kShapes{{{Shape::kSphere, "sphere"},
                                              {Shape::kBox, "box"},
                                              {Shape::kCylinder, "cylinder"},
                                              {Shape::kGiven, "given"}}};
inline constexpr EnumNames<Attachment, 2> kAttachments{
    {{Attachment::kRigid, "rigid"}, {Attachment::kCable, "cable"}}};
inline constexpr EnumNames<CableModel, 2> kCableModels{
    {{CableModel::kRigidLink, "rigid_link"}, {CableModel::kSpringDamper, "spring_damper"}}};

/// "sphere" | "box" | "cylinder" | "given"; throws std::invalid_argument listing the names.
inline Shape ParseShape(const std::string& name) { return ParseName(kShapes, name, "payload shape"); }
inline std::string ShapeName(Shape shape) { return NameOf(kShapes, shape); }
/// "rigid" | "cable"; throws std::invalid_argument listing the names.
inline Attachment ParseAttachment(const std::string& name) {
  return ParseName(kAttachments, name, "payload attachment");
}
inline std::string AttachmentName(Attachment attachment) { return NameOf(kAttachments, attachment); }
/// "rigid_link" | "spring_damper"; throws std::invalid_argument listing the names.
inline CableModel ParseCableModel(const std::string& name) {
  return ParseName(kCableModels, name, "cable model");
}
inline std::string CableModelName(CableModel model) { return NameOf(kCableModels, model); }

}  // namespace deltabench::payloads
