#pragma once

#include "wind/frozen_turbulence.h"

namespace deltabench::wind {

/// Von Karman turbulence through its rational approximations (VonKarmanShapeU / VW; second
/// order u, third order v, w), discretised exactly: companion-form state space in
/// distance, transition exp(A h) and Van Loan noise covariance computed once for the fixed
/// grid step. The output variance is that of the rational filters, 0.9687 sigma^2 for u and
/// 0.9623 sigma^2 for v, w (ShapingFilter::variance), not sigma^2: the approximations follow
/// the von Karman PSD within -3.3 %..+2.8 % (u) and -4.5 %..+1.5 % (v, w) for L Omega <= 10
/// and fall off faster beyond.
class VonKarmanTurbulence final : public FrozenTurbulence {
 public:
  VonKarmanTurbulence(const TurbulenceParameters& params, const MeanWindProfile& mean,
                      const FrozenFieldOptions& options, const RandomStream& stream);
};

}  // namespace deltabench::wind
