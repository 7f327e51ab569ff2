#pragma once

#include "wind/frozen_turbulence.h"

namespace deltabench::wind {

/// Dryden turbulence (FrozenTurbulence with DrydenShapeU / DrydenShapeVW): exact
/// discretisation of the first-order u and second-order v, w filters in distance.
class DrydenTurbulence final : public FrozenTurbulence {
 public:
  DrydenTurbulence(const TurbulenceParameters& params, const MeanWindProfile& mean,
                   const FrozenFieldOptions& options, const RandomStream& stream);
};

}  // namespace deltabench::wind
