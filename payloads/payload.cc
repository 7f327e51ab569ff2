#include "payloads/payload.h"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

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
  if (spec.mass > 0.0 && spec.mass < kMinPayloadMass) {
    // lighter, its inertia underflows (1e-320 kg gives 0 kg m^2): no body to simulate
    char mass[32];
    const auto end = std::to_chars(mass, mass + sizeof mass, spec.mass).ptr;  // as written
    throw std::invalid_argument("payload.mass = " + std::string(mass, end) +
                                " kg is too light to simulate: expected 0 (no payload) or at "
                                "least 1e-06 kg");
  }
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

namespace {

// every enum value with its name, once
template <typename E, std::size_t N>
using NameTable = std::array<std::pair<E, const char*>, N>;

constexpr NameTable<Attachment, 2> kAttachments{
    {{Attachment::kRigid, "rigid"}, {Attachment::kCable, "cable"}}};
constexpr NameTable<CableModel, 2> kCableModels{
    {{CableModel::kRigidLink, "rigid_link"}, {CableModel::kSpringDamper, "spring_damper"}}};
constexpr NameTable<Shape, 4> kShapes{{{Shape::kSphere, "sphere"},
                                       {Shape::kBox, "box"},
                                       {Shape::kCylinder, "cylinder"},
                                       {Shape::kGiven, "given"}}};

template <typename E, std::size_t N>
E ParseName(const NameTable<E, N>& table, const std::string& name, const std::string& what) {
  std::string expected;
  for (const auto& [value, text] : table) {
    if (name == text) return value;
    expected += (expected.empty() ? "" : ", ") + std::string(text);
  }
  throw std::invalid_argument("unknown " + what + " '" + name + "' (expected " + expected + ")");
}

template <typename E, std::size_t N>
std::string NameOf(const NameTable<E, N>& table, E value) {
  for (const auto& [v, text] : table) {
    if (v == value) return text;
  }
  return "invalid(" + std::to_string(static_cast<int>(value)) + ")";
}

}  // namespace

Attachment ParseAttachment(const std::string& name) {
  return ParseName(kAttachments, name, "payload attachment");
}
std::string AttachmentName(Attachment attachment) { return NameOf(kAttachments, attachment); }

CableModel ParseCableModel(const std::string& name) {
  return ParseName(kCableModels, name, "cable model");
}
std::string CableModelName(CableModel model) { return NameOf(kCableModels, model); }

Shape ParseShape(const std::string& name) { return ParseName(kShapes, name, "payload shape"); }
std::string ShapeName(Shape shape) { return NameOf(kShapes, shape); }

}  // namespace deltabench::payloads
