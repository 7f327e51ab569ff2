#include "wind/von_karman_turbulence.h"

namespace deltabench::wind {

VonKarmanTurbulence::VonKarmanTurbulence(const TurbulenceParameters& params,
                                         const MeanWindProfile& mean,
                                         const FrozenFieldOptions& options,
                                         const RandomStream& stream)
    : FrozenTurbulence({VonKarmanShapeU(), VonKarmanShapeVW(), VonKarmanShapeVW()}, params, mean,
                       options, stream) {}

}  // namespace deltabench::wind
