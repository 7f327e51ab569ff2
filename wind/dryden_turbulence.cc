#include "wind/dryden_turbulence.h"

namespace deltabench::wind {

DrydenTurbulence::DrydenTurbulence(const TurbulenceParameters& params, const MeanWindProfile& mean,
                                   const FrozenFieldOptions& options, const RandomStream& stream)
    : FrozenTurbulence({DrydenShapeU(), DrydenShapeVW(), DrydenShapeVW()}, params, mean, options,
                       stream) {}

}  // namespace deltabench::wind
