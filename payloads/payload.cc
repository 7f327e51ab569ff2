#include "payloads/payload.h"

#include <cmath>
#include <stdexcept>

namespace deltabench::payloads {

Eigen::Vector3d PrincipalInertia(const PayloadSpec& spec) {
  const double m = spec.mass;
  switch (spec.shape) {
    case Shape::kSphere: {
      const double i = 0.4 * m * spec.radius * spec.radius;
      return {i, i, i};
    }
    case Shape::kBox: {
      const Eigen::Vector3d s2 = spec.box_size.cwiseProduct(spec.box_size);
      return {m * (s2.y() + s2.z()) / 12.0, m * (s2.x() + s2.z()) / 12.0,
              m * (s2.x() + s2.y()) / 12.0};
    }
    case Shape::kCylinder: {
      const double r2 = spec.radius * spec.radius;
      const double h2 = spec.height * spec.height;
      const double ixy = m * (3.0 * r2 + h2) / 12.0;
      return {ixy, ixy, 0.5 * m * r2};
    }
    case Shape::kGiven:
      return spec.inertia_diag;
  }
  return spec.inertia_diag;
}

void Validate(const PayloadSpec& spec) {
  if (!(spec.mass >= 0.0)) throw std::invalid_argument("payload.mass must be >= 0");
  if (spec.shape == Shape::kSphere || spec.shape == Shape::kCylinder) {
    if (!(spec.radius > 0.0)) throw std::invalid_argument("payload.radius must be > 0");
  }
  if (spec.shape == Shape::kCylinder && !(spec.height > 0.0)) {
    throw std::invalid_argument("payload.height must be > 0");
  }
  if (spec.shape == Shape::kBox && !(spec.box_size.minCoeff() > 0.0)) {
    throw std::invalid_argument("payload.box_size must be > 0 in every axis");
  }
  if (spec.shape == Shape::kGiven) {
    const Eigen::Vector3d& i = spec.inertia_diag;
    const bool triangle = i.x() + i.y() >= i.z() && i.y() + i.z() >= i.x() && i.x() + i.z() >= i.y();
    if (!(i.minCoeff() > 0.0) || !triangle) {
      throw std::invalid_argument(
          "payload.inertia must be positive and satisfy the triangle inequality");
    }
  }
  if (spec.attachment == Attachment::kCable) {
    if (!(spec.cable_length > 0.0) || !std::isfinite(spec.cable_length)) {
      throw std::invalid_argument("payload.cable_length must be > 0");
    }
    if (!spec.cable_anchor.allFinite()) {
      throw std::invalid_argument("payload.cable_anchor must be finite");
    }
    if (spec.cable_model == CableModel::kSpringDamper) {
      if (!(spec.cable_stiffness > 0.0) || !std::isfinite(spec.cable_stiffness)) {
        throw std::invalid_argument("payload.cable_stiffness must be > 0");
      }
      if (!(spec.cable_damping >= 0.0) || !std::isfinite(spec.cable_damping)) {
        throw std::invalid_argument("payload.cable_damping must be >= 0");
      }
    }
  }
}

Attachment ParseAttachment(const std::string& name) {
  if (name == "rigid") return Attachment::kRigid;
  if (name == "cable") return Attachment::kCable;
  throw std::invalid_argument("unknown payload attachment '" + name +
                              "' (expected rigid or cable)");
}

std::string AttachmentName(Attachment attachment) {
  return attachment == Attachment::kCable ? "cable" : "rigid";
}

CableModel ParseCableModel(const std::string& name) {
  if (name == "rigid_link") return CableModel::kRigidLink;
  if (name == "spring_damper") return CableModel::kSpringDamper;
  throw std::invalid_argument("unknown cable model '" + name +
                              "' (expected rigid_link or spring_damper)");
}

std::string CableModelName(CableModel model) {
  return model == CableModel::kSpringDamper ? "spring_damper" : "rigid_link";
}

Shape ParseShape(const std::string& name) {
  if (name == "sphere") return Shape::kSphere;
  if (name == "box") return Shape::kBox;
  if (name == "cylinder") return Shape::kCylinder;
  if (name == "given") return Shape::kGiven;
  throw std::invalid_argument("unknown payload shape '" + name +
                              "' (expected sphere, box, cylinder or given)");
}

std::string ShapeName(Shape shape) {
  switch (shape) {
    case Shape::kSphere: return "sphere";
    case Shape::kBox: return "box";
    case Shape::kCylinder: return "cylinder";
    case Shape::kGiven: return "given";
  }
  return "given";
}

}  // namespace deltabench::payloads
