#pragma once

#include "physics/vehicle_config.h"

namespace deltabench::physics {

/// Checks a vehicle configuration: every field a value its key accepts (VehicleSpecs, one
/// message shape: "key 'quad.k_f' value '0': expected a number in [1e-09, 0.01] ..."), then
/// what no single key can say (omega_max above omega_min, the servo range, rods that do not
/// cross, an initial pose inside the range that the linkage can close, inertias that satisfy
/// the triangle inequality, a unit initial attitude). Throws std::invalid_argument naming the
/// keys.
void ValidateVehicleConfig(const VehicleConfig& config);

}  // namespace deltabench::physics
