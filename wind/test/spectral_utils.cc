#include "wind/test/spectral_utils.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace deltabench::wind::test {

std::vector<std::complex<double>> Twiddles(size_t n) {
  std::vector<std::complex<double>> w(n / 2);
  for (size_t k = 0; k < n / 2; ++k) {
    w[k] = std::polar(1.0, -2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n));
  }
  return w;
}

void Fft(std::vector<std::complex<double>>& a) { Fft(a, Twiddles(a.size())); }

void Fft(std::vector<std::complex<double>>& a, const std::vector<std::complex<double>>& twiddles) {
  const size_t n = a.size();
  if (n == 0 || (n & (n - 1)) != 0 || twiddles.size() != n / 2) {
    throw std::invalid_argument("Fft: size not a power of 2 or wrong twiddle table");
  }
  // bit reversal
  for (size_t i = 1, j = 0; i < n; ++i) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  // butterflies on the interleaved (re, im) doubles
  double* d = reinterpret_cast<double*>(a.data());
  const double* tw = reinterpret_cast<const double*>(twiddles.data());
  for (size_t len = 2; len <= n; len <<= 1) {
    const size_t half = len / 2;
    const size_t stride = n / len;
    for (size_t i = 0; i < n; i += len) {
      double* lo = d + 2 * i;
      double* hi = d + 2 * (i + half);
      for (size_t k = 0; k < half; ++k) {
        const double wr = tw[2 * k * stride];
        const double wi = tw[2 * k * stride + 1];
        const double xr = hi[2 * k];
        const double xi = hi[2 * k + 1];
        const double vr = xr * wr - xi * wi;
        const double vi = xr * wi + xi * wr;
        const double ur = lo[2 * k];
        const double ui = lo[2 * k + 1];
        lo[2 * k] = ur + vr;
        lo[2 * k + 1] = ui + vi;
        hi[2 * k] = ur - vr;
        hi[2 * k + 1] = ui - vi;
      }
    }
  }
}

WelchPsd::WelchPsd(int n_fft, double dt)
    : n_(n_fft), dt_(dt), sum_(static_cast<size_t>(n_fft / 2 + 1), 0.0) {
  window_.resize(static_cast<size_t>(n_));
  window_power_ = 0.0;
  for (int i = 0; i < n_; ++i) {
    // periodic Hann (exact 50 % overlap-add)
    const double w = 0.5 * (1.0 - std::cos(2.0 * M_PI * i / n_));
    window_[static_cast<size_t>(i)] = w;
    window_power_ += w * w;
  }
  buf_.resize(static_cast<size_t>(n_ / 2));
  twiddles_ = Twiddles(static_cast<size_t>(n_ / 2));
  rotation_.resize(static_cast<size_t>(n_ / 2 + 1));
  for (int k = 0; k <= n_ / 2; ++k) {
    rotation_[static_cast<size_t>(k)] = std::polar(1.0, -2.0 * M_PI * k / n_);
  }
}

void WelchPsd::Add(const std::vector<double>& x) {
  // a real segment of n points through one complex FFT of n/2 points
  const size_t n = static_cast<size_t>(n_);
  const size_t half = n / 2;
  const size_t hop = n / 2;
  for (size_t start = 0; start + n <= x.size(); start += hop) {
    for (size_t i = 0; i < half; ++i) {
      buf_[i] = std::complex<double>(x[start + 2 * i] * window_[2 * i],
                                     x[start + 2 * i + 1] * window_[2 * i + 1]);
    }
    Fft(buf_, twiddles_);
    for (size_t k = 0; k <= half; ++k) {
      const std::complex<double> zk = buf_[k % half];
      const std::complex<double> zc = std::conj(buf_[(half - k) % half]);
      const std::complex<double> even = 0.5 * (zk + zc);
      const std::complex<double> odd = std::complex<double>(0.0, -0.5) * (zk - zc);
      const std::complex<double> xk = even + rotation_[k] * odd;
      sum_[k] += xk.real() * xk.real() + xk.imag() * xk.imag();
    }
    ++segments_;
  }
}

std::vector<double> WelchPsd::Psd() const {
  std::vector<double> p(sum_.size());
  const double scale = 2.0 * dt_ / (window_power_ * static_cast<double>(segments_));
  for (size_t k = 0; k < p.size(); ++k) p[k] = sum_[k] * scale;
  return p;
}

std::vector<Band> ThirdDecadeBands(int n_fft) {
  std::vector<Band> bands;
  const int nyquist = n_fft / 2;
  double lo = 4.0;
  while (true) {
    const double hi = lo * std::pow(10.0, 1.0 / 3.0);
    const int k_lo = static_cast<int>(std::ceil(lo));
    int k_hi = static_cast<int>(std::ceil(hi));
    if (k_lo >= nyquist) break;
    if (k_hi > nyquist) k_hi = nyquist;
    if (k_hi > k_lo) bands.push_back(Band{k_lo, k_hi});
    lo = hi;
  }
  return bands;
}

int NextPowerOfTwo(double x) {
  int n = 1;
  while (n < x) n <<= 1;
  return n;
}

SampledProcess::SampledProcess(const std::vector<double>& num, const std::vector<double>& den,
                               double c, double sigma, double h) {
  n_ = static_cast<int>(den.size()) - 1;
  const double lead = den.back();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n_, n_);
  for (int i = 0; i + 1 < n_; ++i) a(i, i + 1) = 1.0;
  for (int j = 0; j < n_; ++j) a(n_ - 1, j) = -den[static_cast<size_t>(j)] / lead;
  c_ = Eigen::RowVectorXcd::Zero(n_);
  for (size_t j = 0; j < num.size(); ++j) c_(static_cast<Eigen::Index>(j)) = num[j] / lead;
  g_ = sigma * std::sqrt(c);
  Eigen::EigenSolver<Eigen::MatrixXd> es(a);
  lambda_ = es.eigenvalues();
  v_ = es.eigenvectors();
  v_inv_ = v_.inverse();
  // P = int_0^inf e^{A t} B B^T e^{A^T t} dt in the eigenbasis
  Eigen::VectorXcd bt = v_inv_.col(n_ - 1);  // V^-1 B, B = e_n
  Eigen::MatrixXcd m(n_, n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      m(i, j) = -bt(i) * std::conj(bt(j)) / (lambda_(i) + std::conj(lambda_(j)));
    }
  }
  p_ = v_ * m * v_.adjoint();
  phi_ = Exp(h);
}

Eigen::MatrixXcd SampledProcess::Exp(double eta) const {
  Eigen::VectorXcd e(n_);
  for (int i = 0; i < n_; ++i) e(i) = std::exp(lambda_(i) * eta);
  return v_ * e.asDiagonal() * v_inv_;
}

double SampledProcess::Variance() const {
  return g_ * g_ * (c_ * p_ * c_.transpose())(0, 0).real();
}

double SampledProcess::Autocovariance(double lag_eta) const {
  return g_ * g_ * (c_ * Exp(lag_eta) * p_ * c_.transpose())(0, 0).real();
}

double SampledProcess::Spectrum(double theta) const {
  const std::complex<double> z = std::polar(1.0, -theta);
  const Eigen::MatrixXcd id = Eigen::MatrixXcd::Identity(n_, n_);
  const Eigen::MatrixXcd phiz = phi_ * z;
  const Eigen::MatrixXcd sum = phiz * (id - phiz).inverse();  // sum_{k>=1} Phi^k z^k
  const std::complex<double> tail = (c_ * sum * p_ * c_.transpose())(0, 0);
  return g_ * g_ * ((c_ * p_ * c_.transpose())(0, 0).real() + 2.0 * tail.real());
}

double DrydenSpectrumU(double s2, double d, double theta) {
  const double a = std::exp(-d);
  return s2 * (1.0 - a * a) / (1.0 - 2.0 * a * std::cos(theta) + a * a);
}

double DrydenSpectrumVW(double s2, double d, double theta) {
  const std::complex<double> z = std::exp(-d) * std::polar(1.0, -theta);
  const std::complex<double> one(1.0, 0.0);
  const std::complex<double> s = z / (one - z) - 0.5 * d * z / ((one - z) * (one - z));
  return s2 * (1.0 + 2.0 * s.real());
}

}  // namespace deltabench::wind::test
