#include "kinematics/delta_geometry_spec.h"

#include <cmath>

namespace deltabench::kinematics {

const params::SpecList<DeltaGeometry>& DeltaGeometrySpecs() {
  using G = DeltaGeometry;
  static const params::SpecList<G> specs{
      params::Number<G>("arm.base_radius", &G::base_radius, 1e-3, 1.0, "m",
                        "static-platform circumradius R (servo axes)"),
      params::Number<G>("arm.effector_radius", &G::effector_radius, 0.0, 1.0, "m",
                        "moving-platform circumradius r"),
      params::Number<G>("arm.upper_arm", &G::upper_arm, 1e-3, 2.0, "m", "upper-arm length L_u"),
      params::Number<G>("arm.lower_arm", &G::lower_arm, 1e-3, 2.0, "m",
                        "lower-arm (parallelogram) length L_l"),
      params::Number<G>("arm.q_min", &G::q_min, params::Between(-M_PI, M_PI), "rad",
                        "lowest servo angle (below horizontal positive)"),
      params::Number<G>("arm.q_max", &G::q_max, params::Between(-M_PI, M_PI), "rad",
                        "highest servo angle"),
      params::Number<G>("arm.singularity_tolerance", &G::singularity_tolerance, 1e-9, 0.5, "",
                        "normalised conditioning bound for singularities"),
  };
  return specs;
}

}  // namespace deltabench::kinematics
