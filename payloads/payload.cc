#include "payloads/payload.h"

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

const params::SpecList<PayloadSpec>& Specs() {
  using P = PayloadSpec;
  static const params::SpecList<P> specs{
      params::Number<P>("payload.mass", &P::mass, 0.0, 10.0, "kg", "payload mass (0: none)"),
      params::Vector3<P>("payload.com_offset", &P::com_offset, -1.0, 1.0, "m",
                         "payload centre of mass from the platform centre (frame A)"),
      params::Enum<P, Shape>("payload.shape", &P::shape,
                             {Shape::kSphere, Shape::kBox, Shape::kCylinder, Shape::kGiven},
                             ShapeName, "shape the inertia is derived from"),
      params::Number<P>("payload.radius", &P::radius, 1e-4, 1.0, "m", "sphere / cylinder radius"),
      params::Vector3<P>("payload.box_size", &P::box_size, 1e-4, 2.0, "m", "box edge lengths"),
      params::Number<P>("payload.height", &P::height, 1e-4, 2.0, "m", "cylinder height"),
      params::Vector3<P>("payload.inertia", &P::inertia_diag, 0.0, 10.0, "kg m^2",
                         "principal inertia for shape = given"),
      params::Enum<P, Attachment>(
          "payload.attachment", &P::attachment, {Attachment::kRigid, Attachment::kCable},
          AttachmentName,
          "rigid: fixed at com_offset; cable: hanging cable_length below cable_anchor"),
      params::Vector3<P>("payload.cable_anchor", &P::cable_anchor, -1.0, 1.0, "m",
                         "cable's top point from the platform centre (frame A)"),
      params::Number<P>("payload.cable_length", &P::cable_length, 1e-3, 10.0, "m",
                        "cable anchor to payload centre of mass (spring: rest length)"),
      params::Enum<P, CableModel>(
          "payload.cable_model", &P::cable_model,
          {CableModel::kRigidLink, CableModel::kSpringDamper}, CableModelName,
          "cable as a massless rigid rod (ball joint at the anchor) or a pull-only "
          "spring-damper"),
      params::Number<P>("payload.cable_stiffness", &P::cable_stiffness, 1e-3, 1e7, "N/m",
                        "spring-damper cable stiffness"),
      params::Number<P>("payload.cable_damping", &P::cable_damping, 0.0, 1e5, "N s/m",
                        "spring-damper cable axial damping"),
  };
  return specs;
}

void Validate(const PayloadSpec& spec) {
  params::Check(spec, Specs());
  ValidateAcrossKeys(spec);
}

void ValidateAcrossKeys(const PayloadSpec& spec) {
  if (spec.mass > 0.0 && spec.mass < kMinPayloadMass) {
    // lighter, its inertia underflows (1e-320 kg gives 0 kg m^2): no body to simulate
    throw std::invalid_argument(params::KeyOf(Specs(), &PayloadSpec::mass) + " = " +
                                FormatDouble(spec.mass) +
                                " kg is too light to simulate: expected 0 (no payload) or at "
                                "least " + FormatDouble(kMinPayloadMass) + " kg");
  }
  if (spec.shape == Shape::kGiven) {
    const Eigen::Vector3d& i = spec.inertia_diag;
    const bool triangle = i.x() + i.y() >= i.z() && i.y() + i.z() >= i.x() && i.x() + i.z() >= i.y();
    if (!(i.minCoeff() > 0.0) || !triangle) {
      throw std::invalid_argument(params::KeyOf(Specs(), &PayloadSpec::inertia_diag) +
                                  " must be positive and satisfy the triangle inequality "
                                  "(with " + params::KeyOf(Specs(), &PayloadSpec::shape) +
                                  " = given)");
    }
  }
}

}  // namespace deltabench::payloads
