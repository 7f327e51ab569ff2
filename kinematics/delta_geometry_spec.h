#pragma once

#include "common/param_spec.h"
#include "kinematics/delta_kinematics.h"

namespace deltabench::kinematics {

/// The keys of the delta arm's geometry (arm.base_radius, ..., arm.singularity_tolerance),
/// each with its unit, range and help (common/param_spec.h).
const params::SpecList<DeltaGeometry>& DeltaGeometrySpecs();

}  // namespace deltabench::kinematics
