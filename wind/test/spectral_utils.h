#pragma once

#include <complex>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace deltabench::wind::test {

/// In-place iterative radix-2 FFT (forward, e^{-j 2 pi k n / N}); size a power of two.
void Fft(std::vector<std::complex<double>>& a);

/// The same with a precomputed table of the N/2 twiddles e^{-j 2 pi k / N} (see Twiddles).
void Fft(std::vector<std::complex<double>>& a, const std::vector<std::complex<double>>& twiddles);
std::vector<std::complex<double>> Twiddles(size_t n);

/// Welch's one-sided PSD estimate: Hann window, 50 % overlap, averaged over every segment
/// of every series added.
class WelchPsd {
 public:
  WelchPsd(int n_fft, double dt);
  void Add(const std::vector<double>& x);
  /// One-sided PSD [unit^2/Hz] at bins k = 0..n_fft/2.
  [[nodiscard]] std::vector<double> Psd() const;
  [[nodiscard]] std::int64_t segments() const { return segments_; }
  [[nodiscard]] double df() const { return 1.0 / (n_ * dt_); }
  [[nodiscard]] int n_fft() const { return n_; }

 private:
  int n_;
  double dt_;
  std::vector<double> window_;
  double window_power_;
  std::vector<double> sum_;
  std::int64_t segments_{0};
  std::vector<std::complex<double>> buf_;
  std::vector<std::complex<double>> twiddles_;
  std::vector<std::complex<double>> rotation_;  // e^{-j 2 pi k / n}
};

/// A frequency band [k_lo, k_hi) of FFT bins.
struct Band {
  int k_lo;
  int k_hi;
};

/// Bands of 3 per decade from 4 df up to (excluding) the Nyquist bin.
std::vector<Band> ThirdDecadeBands(int n_fft);

/// Smallest power of two >= x.
int NextPowerOfTwo(double x);

/// A continuous stationary Gaussian process y = g C x, dx/deta = A x + B n (unit-intensity
/// white noise in the normalised distance eta = s / L), sampled every h in eta.
/// Computed independently of the library: eigen-decomposition of A (no Taylor series,
/// no Kronecker Lyapunov solve).
class SampledProcess {
 public:
  /// From a rational shape N(q)/D(q) (ascending coefficients), c and sigma as in
  /// wind::RationalShape; h = V dt / L.
  SampledProcess(const std::vector<double>& num, const std::vector<double>& den, double c,
                 double sigma, double h);
  /// Stationary variance.
  [[nodiscard]] double Variance() const;
  /// Autocovariance at a lag of `lag_eta` in eta.
  [[nodiscard]] double Autocovariance(double lag_eta) const;
  /// Two-sided discrete-time spectrum S(theta) = sum_k r_k e^{-j k theta}.
  [[nodiscard]] double Spectrum(double theta) const;

 private:
  [[nodiscard]] Eigen::MatrixXcd Exp(double eta) const;
  int n_;
  double g_;
  Eigen::VectorXcd lambda_;
  Eigen::MatrixXcd v_, v_inv_;
  Eigen::MatrixXcd p_;
  Eigen::RowVectorXcd c_;
  Eigen::MatrixXcd phi_;
};

/// The sampled spectra of the Dryden autocorrelations, closed form:
/// u: r_k = s2 a^k; v,w: r_k = s2 (1 - k d / 2) a^k, a = e^{-d}, d = dt / tau.
double DrydenSpectrumU(double s2, double d, double theta);
double DrydenSpectrumVW(double s2, double d, double theta);

}  // namespace deltabench::wind::test
