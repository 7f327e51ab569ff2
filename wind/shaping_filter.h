#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/random_stream.h"

namespace deltabench::wind {

/// A rational spectral shape R(q) = N(q) / D(q) in the dimensionless spatial Laplace
/// variable q = L d/ds (s the distance [m], L the scale length [m]). The one-sided spatial
/// PSD it stands for is Phi(Omega) = sigma^2 (c L / pi) |R(j L Omega)|^2, Omega in rad/m.
struct RationalShape {
  std::vector<double> numerator;    ///< ascending powers of q; degree < that of denominator
  std::vector<double> denominator;  ///< ascending powers of q; denominator[0] != 0
  double c{1.0};                    ///< the factor c of the PSD above (2 for u, 1 for v, w)
};

/// Dryden shapes (MIL-F-8785C lengths): u: 1/(1+q), c = 2; v, w: (1+sqrt3 q)/(1+q)^2, c = 1.
RationalShape DrydenShapeU();
RationalShape DrydenShapeVW();
/// Rational approximations of the von Karman spectra (MIL-F-8785C lengths):
/// u: (1 + 0.25 q)/(1 + 1.357 q + 0.1987 q^2), c = 2;
/// v, w: (1 + 2.7478 q + 0.3398 q^2)/(1 + 2.9958 q + 1.9754 q^2 + 0.1539 q^3), c = 1.
RationalShape VonKarmanShapeU();
RationalShape VonKarmanShapeVW();

/// Matrix exponential (scaling and squaring with a Taylor series; accurate to ~1e-15 for the
/// small, well-conditioned matrices used here).
Eigen::MatrixXd MatrixExponential(const Eigen::MatrixXd& m);

/// Solves the continuous Lyapunov equation A P + P A^T + G = 0 for a stable A (n <= 3 here;
/// Kronecker form solved with full-pivoting LU).
Eigen::MatrixXd SolveContinuousLyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g);

/// One channel of turbulence: the shape R realised as a state-space model in the normalised
/// distance eta = s / L, driven by unit-intensity white noise in eta,
///   dx/deta = A x + B n,   y = sigma sqrt(c) C x,
/// with A, B, C the controllable canonical (companion) form of R. Discretised EXACTLY for
/// the fixed distance step h = step / L: Phi = exp(A h), and the noise covariance
/// Q_d = int_0^h exp(A r) B B^T exp(A^T r) dr from Van Loan's block exponential (accurate
/// also for tiny h, where P - Phi P Phi^T would cancel), factored by a symmetric eigen
/// decomposition with negative rounding-level eigenvalues clamped to zero. The sampled
/// output is therefore exactly the continuous process at the grid points (an AR(1) process
/// for Dryden u, ARMA for the others), at any step. The initial state is drawn from the
/// stationary covariance P (A P + P A^T + B B^T = 0).
class ShapingFilter {
 public:
  /// Up to third order, no heap use when stepping.
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;

  /// `sigma` [m/s] >= 0, `length` [m] > 0, `step` [m] > 0 (the grid step in distance).
  /// Throws std::invalid_argument for an unsupported shape (order 0 or > 3, not strictly
  /// proper) or non-positive length/step.
  ShapingFilter(const RationalShape& shape, double sigma, double length, double step);

  /// Draws the state from the stationary distribution N(0, P).
  void DrawStationary(RandomStream& rng);
  /// Advances one grid step (draws order() normals) and returns the new output [m/s].
  double Step(RandomStream& rng);
  /// Output [m/s] for the current state.
  [[nodiscard]] double Output() const { return gain_ * c_.dot(x_); }

  /// Stationary output variance [(m/s)^2] = sigma^2 c C P C^T (= sigma^2 for Dryden).
  [[nodiscard]] double variance() const;
  [[nodiscard]] int order() const { return n_; }
  [[nodiscard]] const Matrix& a() const { return a_; }
  [[nodiscard]] const Matrix& transition() const { return phi_; }
  [[nodiscard]] const Matrix& noise_covariance() const { return q_; }
  [[nodiscard]] const Matrix& stationary_covariance() const { return p_; }
  [[nodiscard]] const Vector& output_row() const { return c_; }
  [[nodiscard]] double gain() const { return gain_; }

 private:
  int n_{0};
  Matrix a_;
  Vector b_;
  Vector c_;
  Matrix phi_;
  Matrix q_;
  Matrix noise_factor_;
  Matrix p_;
  Matrix p_factor_;
  double gain_{0.0};
  Vector x_;
  Vector noise_;
};

}  // namespace deltabench::wind
