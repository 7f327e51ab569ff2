#pragma once

#include "common/param_spec.h"
#include "control/delta_kinematics.h"

namespace deltabench::control {

/// The keys of the delta arm's geometry (arm.base_radius, ..., arm.singularity_tolerance),
/// each with its unit, range and help (common/param_spec.h).
const params::SpecList<DeltaGeometry>& DeltaGeometrySpecs();

}  // namespace deltabench::control
