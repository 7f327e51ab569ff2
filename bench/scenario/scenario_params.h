#pragma once

#include "bench/scenario/params.h"

namespace deltabench::bench {

/// Registers every key of a scenario file (sections [episode], [world], [quad], [arm],
/// [servo], [payload], ...) with its range and unit.
void RegisterScenarioParams(ParamTable* table);

/// Controller, belief, sensor and termination keys (part of the scenario table).
void RegisterFlightParams(ParamTable* table);

/// [estimator] keys (part of the scenario table).
void RegisterEstimatorParams(ParamTable* table);

/// [wind] keys (part of the scenario table).
void RegisterWindParams(ParamTable* table);

}  // namespace deltabench::bench
