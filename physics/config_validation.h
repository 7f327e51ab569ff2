#pragma once

#include "physics/vehicle_config.h"

namespace deltabench::physics {

/// Checks every field of a vehicle configuration. Throws std::invalid_argument with a
/// message that names the field (e.g. "quad.k_f"), the bad value and the expected range.
void ValidateVehicleConfig(const VehicleConfig& config);

}  // namespace deltabench::physics
