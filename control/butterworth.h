#pragma once

#include <Eigen/Core>
#include <complex>
#include <type_traits>

namespace deltabench::control {

/// Coefficients of a discrete biquad
///
///   H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
struct BiquadCoefficients {
  double b0{1.0};
  double b1{0.0};
  double b2{0.0};
  double a1{0.0};
  double a2{0.0};

  /// H(e^{j 2 pi f / f_s}): the discrete frequency response at f [Hz] for the sample
  /// rate f_s [Hz] (any f; it is periodic in f_s).
  [[nodiscard]] std::complex<double> Response(double frequency_hz, double sample_rate_hz) const;
  /// H(1), the gain for a constant input (1 for a low-pass, 0 for a high-pass).
  [[nodiscard]] double DcGain() const { return (b0 + b1 + b2) / (1.0 + a1 + a2); }
};

enum class FilterKind { kLowPass, kHighPass };

/// Second-order Butterworth design by the bilinear transform with frequency prewarping.
///
/// Analog prototypes (w_c the prewarped cut-off): LP w_c^2 / (s^2 + sqrt2 w_c s + w_c^2),
/// HP s^2 / (same). Bilinear s = (2/T)(1 - z^-1)/(1 + z^-1) with w_c = (2/T) tan(pi f_c/f_s),
/// so with K = tan(pi f_c / f_s) and a0 = 1 + sqrt2 K + K^2:
///   LP: b = K^2 (1, 2, 1) / a0,  HP: b = (1, -2, 1) / a0,
///   a1 = 2 (K^2 - 1) / a0,       a2 = (1 - sqrt2 K + K^2) / a0.
/// The discrete response at f equals the analog prototype at the prewarped frequency
/// tan(pi f / f_s) / K, so at f = f_c exactly |H| = 1/sqrt2 and the phase is -90 deg (LP)
/// or +90 deg (HP). Throws std::invalid_argument unless f_s > 0 and 0 < f_c < f_s / 2
/// (all finite).
[[nodiscard]] BiquadCoefficients DesignButterworth2(FilterKind kind, double cutoff_hz,
                                                    double sample_rate_hz);

namespace internal {
template <typename T>
T ZeroOf() {
  if constexpr (std::is_arithmetic_v<T>) {
    return T{0};
  } else {
    return T::Zero();
  }
}
}  // namespace internal

/// A discrete second-order Butterworth low-pass or high-pass filter (see
/// DesignButterworth2), direct form II transposed. T is the value type: double or a
/// fixed-size Eigen vector (Eigen::Vector3d), filtered element-wise with the same
/// coefficients. Call Update once per sample, at the design sample rate.
template <typename T>
class Butterworth2 {
 public:
  /// Throws std::invalid_argument as DesignButterworth2. Starts at rest (as Reset(0)).
  Butterworth2(FilterKind kind, double cutoff_hz, double sample_rate_hz)
      : kind_(kind),
        cutoff_hz_(cutoff_hz),
        sample_rate_hz_(sample_rate_hz),
        c_(DesignButterworth2(kind, cutoff_hz, sample_rate_hz)) {
    Reset(internal::ZeroOf<T>());
  }

  /// Sets the state to the steady state for a constant input `input`: the next outputs
  /// for that input are `input` (LP) or zero (HP) at once.
  void Reset(const T& input) {
    const double gain = kind_ == FilterKind::kLowPass ? 1.0 : 0.0;
    output_ = gain * input;
    // steady state of y = b0 x + s1, s1' = b1 x - a1 y + s2, s2' = b2 x - a2 y
    s2_ = c_.b2 * input - c_.a2 * output_;
    s1_ = output_ - c_.b0 * input;
  }

  /// Filters one sample and returns the output (same units as the input).
  const T& Update(const T& input) {
    output_ = c_.b0 * input + s1_;
    s1_ = c_.b1 * input - c_.a1 * output_ + s2_;
    s2_ = c_.b2 * input - c_.a2 * output_;
    return output_;
  }

  /// The last output (after Reset: the steady-state output).
  [[nodiscard]] const T& output() const { return output_; }
  [[nodiscard]] const BiquadCoefficients& coefficients() const { return c_; }
  [[nodiscard]] FilterKind kind() const { return kind_; }
  [[nodiscard]] double cutoff_hz() const { return cutoff_hz_; }            ///< Hz
  [[nodiscard]] double sample_rate_hz() const { return sample_rate_hz_; }  ///< Hz

 private:
  FilterKind kind_;
  double cutoff_hz_;
  double sample_rate_hz_;
  BiquadCoefficients c_;
  T s1_{internal::ZeroOf<T>()};
  T s2_{internal::ZeroOf<T>()};
  T output_{internal::ZeroOf<T>()};
};

/// Splits a signal into a low band and a high band that sum exactly to it:
/// low = Butterworth2 LP(x), high = x - low, i.e. H_high = 1 - H_LP.
///
/// Why not a Butterworth LP and HP at the same cut-off (model.md §4): their sum is
/// (s^2 + w_c^2) / (s^2 + sqrt2 w_c s + w_c^2), a notch. At f_c the LP is -90 deg and the HP
/// +90 deg, both 1/sqrt2, and they cancel: a disturbance at the cut-off would be
/// compensated by neither band. With high = 1 - LP the two bands add to 1 at every
/// frequency (to rounding). The price: 1 - LP is a high-pass that rises only as
/// sqrt2 s / w_c (first order, 20 dB/dec) below f_c and peaks at |1 - LP| = sqrt(1.5) at f_c
/// (the prewarped prototype), so the low band leaks into the high band more than with a
/// second-order HP.
template <typename T>
class ComplementarySplit {
 public:
  /// Throws std::invalid_argument as DesignButterworth2.
  ComplementarySplit(double cutoff_hz, double sample_rate_hz)
      : low_pass_(FilterKind::kLowPass, cutoff_hz, sample_rate_hz) {}

  /// Steady state for a constant input: low = input, high = 0.
  void Reset(const T& input) {
    low_pass_.Reset(input);
    high_ = input - low_pass_.output();
  }
  /// Filters one sample; read low() and high() afterwards.
  void Update(const T& input) {
    low_pass_.Update(input);
    high_ = input - low_pass_.output();
  }
  [[nodiscard]] const T& low() const { return low_pass_.output(); }
  [[nodiscard]] const T& high() const { return high_; }
  [[nodiscard]] const Butterworth2<T>& low_pass() const { return low_pass_; }

 private:
  Butterworth2<T> low_pass_;
  T high_{internal::ZeroOf<T>()};
};

}  // namespace deltabench::control
