#include "control/butterworth.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include "common/constants.h"
#include "common/number_text.h"

namespace deltabench::control {
std::complex<double> BiquadCoefficients::Response(double frequency_hz,
                                                  double sample_rate_hz) const {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * kPi * frequency_hz / sample_rate_hz);
  const std::complex<double> z2 = z1 * z1;
  return (b0 + b1 * z1 + b2 * z2) / (1.0 + a1 * z1 + a2 * z2);
}

BiquadCoefficients DesignButterworth2(FilterKind kind, double cutoff_hz, double sample_rate_hz) {
  if (!(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0)) {
    throw std::invalid_argument("butterworth: sample rate must be > 0 Hz (got " +
                                FormatShort(sample_rate_hz) + ")");
  }
  if (!(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz)) {
    throw std::invalid_argument("butterworth: cut-off must be in (0, " +
                                FormatShort(0.5 * sample_rate_hz) +
                                ") Hz, below the Nyquist rate of " + FormatShort(sample_rate_hz) +
                                " Hz (got " + FormatShort(cutoff_hz) + ")");
  }
  // prewarped bilinear transform of the second-order Butterworth prototype
  const double k = std::tan(kPi * cutoff_hz / sample_rate_hz);
  const double k2 = k * k;
  const double sqrt2k = std::sqrt(2.0) * k;
  const double a0 = 1.0 + sqrt2k + k2;
  BiquadCoefficients c;
  c.a1 = 2.0 * (k2 - 1.0) / a0;
  c.a2 = (1.0 - sqrt2k + k2) / a0;
  if (kind == FilterKind::kLowPass) {
    c.b0 = k2 / a0;
    c.b1 = 2.0 * k2 / a0;
    c.b2 = k2 / a0;
  } else {
    c.b0 = 1.0 / a0;
    c.b1 = -2.0 / a0;
    c.b2 = 1.0 / a0;
  }
  return c;
}

}  // namespace deltabench::control
