#include "wind/shaping_filter.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace deltabench::wind {

RationalShape DrydenShapeU() { return RationalShape{{1.0}, {1.0, 1.0}, 2.0}; }

RationalShape DrydenShapeVW() { return RationalShape{{1.0, std::sqrt(3.0)}, {1.0, 2.0, 1.0}, 1.0}; }

RationalShape VonKarmanShapeU() { return RationalShape{{1.0, 0.25}, {1.0, 1.357, 0.1987}, 2.0}; }

RationalShape VonKarmanShapeVW() {
  return RationalShape{{1.0, 2.7478, 0.3398}, {1.0, 2.9958, 1.9754, 0.1539}, 1.0};
}

Eigen::MatrixXd MatrixExponential(const Eigen::MatrixXd& m) {
  const Eigen::Index n = m.rows();
  // scale so that the infinity norm is <= 0.5, where 20 Taylor terms are exact to 1e-25
  const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.5) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.5)));
  const Eigen::MatrixXd x = m / std::ldexp(1.0, squarings);
  Eigen::MatrixXd term = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd sum = term;
  for (int k = 1; k <= 20; ++k) {
    term = (term * x) / static_cast<double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = (sum * sum).eval();
  return sum;
}

Eigen::MatrixXd SolveContinuousLyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g) {
  const Eigen::Index n = a.rows();
  // (I (x) A + A (x) I) vec(P) = -vec(G), column-major vec
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      // row of equation (i, j): sum_l A(i,l) P(l,j) + P(i,l) A(j,l)
      const Eigen::Index row = j * n + i;
      for (Eigen::Index l = 0; l < n; ++l) {
        k(row, j * n + l) += a(i, l);
        k(row, l * n + i) += a(j, l);
      }
    }
  }
  Eigen::VectorXd rhs(n * n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) rhs(j * n + i) = -g(i, j);
  }
  const Eigen::VectorXd v = k.fullPivLu().solve(rhs);
  Eigen::MatrixXd p(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) p(i, j) = v(j * n + i);
  }
  return 0.5 * (p + p.transpose());
}

ShapingFilter::ShapingFilter(const RationalShape& shape, double sigma, double length, double step) {
  const auto n_den = static_cast<int>(shape.denominator.size());
  const auto n_num = static_cast<int>(shape.numerator.size());
  n_ = n_den - 1;
  if (n_ < 1 || n_ > 3 || n_num < 1 || n_num > n_) {
    throw std::invalid_argument("wind: unsupported shaping filter (order " + std::to_string(n_) +
                                ", numerator terms " + std::to_string(n_num) + ")");
  }
  if (!(length > 0.0) || !(step > 0.0) || !(sigma >= 0.0) || !(shape.c > 0.0) ||
      shape.denominator.back() == 0.0) {
    throw std::invalid_argument("wind: shaping filter needs length > 0, step > 0, sigma >= 0");
  }
  // controllable canonical form of N(q)/D(q), D made monic
  const double lead = shape.denominator.back();
  a_ = Matrix::Zero(n_, n_);
  for (int i = 0; i + 1 < n_; ++i) a_(i, i + 1) = 1.0;
  for (int j = 0; j < n_; ++j) a_(n_ - 1, j) = -shape.denominator[static_cast<size_t>(j)] / lead;
  b_ = Vector::Zero(n_);
  b_(n_ - 1) = 1.0;
  c_ = Vector::Zero(n_);
  for (int j = 0; j < n_num; ++j) c_(j) = shape.numerator[static_cast<size_t>(j)] / lead;
  gain_ = sigma * std::sqrt(shape.c);

  // exact discretisation for h = step / length (Van Loan)
  const double h = step / length;
  const Eigen::MatrixXd a = a_;
  const Eigen::MatrixXd bbt = b_ * b_.transpose();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2 * n_, 2 * n_);
  m.topLeftCorner(n_, n_) = -a * h;
  m.topRightCorner(n_, n_) = bbt * h;
  m.bottomRightCorner(n_, n_) = a.transpose() * h;
  const Eigen::MatrixXd e = MatrixExponential(m);
  const Eigen::MatrixXd phi = e.bottomRightCorner(n_, n_).transpose();
  Eigen::MatrixXd q = phi * e.topRightCorner(n_, n_);
  q = 0.5 * (q + q.transpose());
  phi_ = phi;
  q_ = q;

  // noise factor S with S S^T = Q_d, clamped to positive semi-definite
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(q);
  Eigen::VectorXd root = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  noise_factor_ = eig.eigenvectors() * root.asDiagonal();

  // stationary covariance and its Cholesky factor
  const Eigen::MatrixXd p = SolveContinuousLyapunov(a, bbt);
  p_ = p;
  p_factor_ = p.llt().matrixL();

  x_ = Vector::Zero(n_);
  noise_ = Vector::Zero(n_);
}

void ShapingFilter::DrawStationary(RandomStream& rng) {
  for (int i = 0; i < n_; ++i) noise_(i) = rng.Normal();
  x_ = p_factor_ * noise_;
}

double ShapingFilter::Step(RandomStream& rng) {
  for (int i = 0; i < n_; ++i) noise_(i) = rng.Normal();
  const Vector next = phi_ * x_ + noise_factor_ * noise_;
  x_ = next;
  return Output();
}

double ShapingFilter::variance() const { return gain_ * gain_ * c_.dot(p_ * c_); }

}  // namespace deltabench::wind
