#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "wind/shaping_filter.h"

namespace deltabench::wind {
namespace {

TEST(ShapingFilter, MatrixExponentialKnownCases) {
  Eigen::MatrixXd r(2, 2);
  const double th = 2.7;
  r << 0, -th, th, 0;
  Eigen::MatrixXd rot(2, 2);
  rot << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
  EXPECT_LT((MatrixExponential(r) - rot).norm(), 1e-14);
  Eigen::MatrixXd j(2, 2);
  j << -3.0, 1.0, 0.0, -3.0;  // Jordan block: e^{-3}[[1,1],[0,1]]
  Eigen::MatrixXd ej(2, 2);
  ej << 1.0, 1.0, 0.0, 1.0;
  EXPECT_LT((MatrixExponential(j) - std::exp(-3.0) * ej).norm(), 1e-15);
}

TEST(ShapingFilter, LyapunovResidual) {
  Eigen::MatrixXd a(3, 3);
  a << 0, 1, 0, 0, 0, 1, -6.5, -12.8, -19.5;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(3, 3);
  g(2, 2) = 1.0;
  const Eigen::MatrixXd p = SolveContinuousLyapunov(a, g);
  EXPECT_LT((a * p + p * a.transpose() + g).norm(), 1e-14);
}

// Dryden u: AR(1) with a = e^{-h}, noise variance P (1 - a^2), P = 1/2 (then gain 2 sigma^2)
TEST(ShapingFilter, DrydenUIsTheExactAr1) {
  for (double h : {1e-6, 1e-3, 0.05, 0.7, 3.0}) {
    const double l = 23.1;
    ShapingFilter f(DrydenShapeU(), 1.7, l, h * l);
    EXPECT_NEAR(f.transition()(0, 0), std::exp(-h), 1e-15) << h;
    EXPECT_NEAR(f.noise_covariance()(0, 0), -0.5 * std::expm1(-2.0 * h), 1e-15 * h + 1e-17) << h;
    EXPECT_NEAR(f.variance(), 1.7 * 1.7, 1e-12);
  }
}

// Dryden v, w against the wind-notes closed forms (normalised: L = 1, Delta = h):
// Phi = e^{-h}[[1+h, h], [-h, 1-h]], P = diag(1/4, 1/4), y ~ x1 + sqrt3 x2,
// Q_d = P - Phi P Phi^T.
TEST(ShapingFilter, DrydenVWMatchesTheNotesClosedForm) {
  for (double h : {1e-5, 1e-3, 0.02, 0.4, 2.0}) {
    ShapingFilter f(DrydenShapeVW(), 0.8, 3.048, h * 3.048);
    Eigen::Matrix2d phi;
    phi << 1 + h, h, -h, 1 - h;
    phi *= std::exp(-h);
    const Eigen::Matrix2d p = 0.25 * Eigen::Matrix2d::Identity();
    const Eigen::Matrix2d q = p - phi * p * phi.transpose();
    EXPECT_LT((Eigen::Matrix2d(f.transition()) - phi).norm(), 1e-14) << h;
    EXPECT_LT((Eigen::Matrix2d(f.stationary_covariance()) - p).norm(), 1e-14) << h;
    EXPECT_LT((Eigen::Matrix2d(f.noise_covariance()) - q).norm(), 1e-14) << h;
    EXPECT_NEAR(f.output_row()(1) / f.output_row()(0), std::sqrt(3.0), 1e-15);
    EXPECT_NEAR(f.variance(), 0.64, 1e-12);
  }
}

// Exact discretisation composes: two steps of h are one step of 2h (Euler or Tustin do not).
TEST(ShapingFilter, DiscretisationComposesExactly) {
  for (const RationalShape& shape :
       {DrydenShapeU(), DrydenShapeVW(), VonKarmanShapeU(), VonKarmanShapeVW()}) {
    ShapingFilter one(shape, 1.0, 10.0, 0.3);
    ShapingFilter two(shape, 1.0, 10.0, 0.6);
    const ShapingFilter::Matrix phi = one.transition();
    const ShapingFilter::Matrix q = one.noise_covariance();
    EXPECT_LT((ShapingFilter::Matrix(phi * phi) - two.transition()).norm(), 1e-14);
    EXPECT_LT(
        (ShapingFilter::Matrix(phi * q * phi.transpose() + q) - two.noise_covariance()).norm(),
        1e-14);
    // stationarity: P = Phi P Phi^T + Q_d
    const ShapingFilter::Matrix p = one.stationary_covariance();
    EXPECT_LT((ShapingFilter::Matrix(phi * p * phi.transpose() + q) - p).norm(), 1e-14);
  }
}

double VonKarmanTrue(bool u, double x) {  // Phi / (sigma^2 L / pi), x = L Omega (8785C)
  const double y = 1.339 * x;
  if (u) return 2.0 / std::pow(1.0 + y * y, 5.0 / 6.0);
  return (1.0 + 8.0 / 3.0 * y * y) / std::pow(1.0 + y * y, 11.0 / 6.0);
}

double Rational(const RationalShape& s, double x) {  // c |R(j x)|^2
  auto poly = [x](const std::vector<double>& c) {
    std::complex<double> v = 0.0, jx(0.0, x), p = 1.0;
    for (double k : c) {
      v += k * p;
      p *= jx;
    }
    return v;
  };
  return s.c * std::norm(poly(s.numerator) / poly(s.denominator));
}

// (1 / pi) int_0^inf c |R(jx)|^2 dx, the variance of a unit-sigma filter of shape s: with
// x = tan(theta) the integrand c |R|^2 sec^2(theta) on [0, pi/2] is smooth and finite at both
// ends (|R|^2 falls as x^-2 or faster), so composite Simpson on 20000 panels is accurate to
// far below 1e-9.
double SpectrumArea(const RationalShape& s) {
  const int n = 20000;  // even
  const double h = 0.5 * M_PI / n;
  auto f = [&s](double theta) {
    if (theta >= 0.5 * M_PI) {
      // the limit x^2 |R(jx)|^2 as x -> inf: (leading numerator coefficient)^2 for a
      // denominator one degree higher with leading coefficient 1 after normalising, else 0
      const std::size_t dn = s.denominator.size() - 1;
      const std::size_t nn = s.numerator.size() - 1;
      if (dn != nn + 1) return 0.0;
      const double r = s.numerator.back() / s.denominator.back();
      return s.c * r * r;
    }
    const double x = std::tan(theta);
    const double sec = 1.0 / std::cos(theta);
    return Rational(s, x) * sec * sec;
  };
  double sum = f(0.0) + f(0.5 * M_PI);
  for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(i * h);
  return sum * h / 3.0 / M_PI;
}

TEST(ShapingFilter, VonKarmanRationalApproximation) {
  double lo[2] = {1e9, 1e9}, hi[2] = {0, 0};
  for (int i = 0; i <= 2000; ++i) {
    const double x = 10.0 * i / 2000.0;
    for (int c = 0; c < 2; ++c) {
      const double r =
          Rational(c == 0 ? VonKarmanShapeU() : VonKarmanShapeVW(), x) / VonKarmanTrue(c == 0, x);
      lo[c] = std::min(lo[c], r);
      hi[c] = std::max(hi[c], r);
    }
  }
  ShapingFilter fu(VonKarmanShapeU(), 1.0, 20.0, 0.1);
  ShapingFilter fv(VonKarmanShapeVW(), 1.0, 20.0, 0.1);
  std::printf(
      "[von_karman] |H|^2/Phi_vK for L Omega in [0, 10]: u %.4f..%.4f, v/w %.4f..%.4f; "
      "filter variance / sigma^2: u %.4f, v/w %.4f\n",
      lo[0], hi[0], lo[1], hi[1], fu.variance(), fv.variance());
  // measured envelope (wind-notes says "0.97-1.02"; it is 0.967-1.028 for u and
  // 0.955-1.015 for v, w with the coefficients as published)
  for (int c = 0; c < 2; ++c) {
    EXPECT_GE(lo[c], 0.95);
    EXPECT_LE(hi[c], 1.03);
  }
  // the filters' variance (from the Lyapunov equation) is the area under their spectrum:
  // sigma^2 (c / pi) int_0^inf |R(jx)|^2 dx (Parseval)
  const double area_u = SpectrumArea(VonKarmanShapeU());
  const double area_vw = SpectrumArea(VonKarmanShapeVW());
  std::printf("[von_karman] spectrum area: u %.10f, v/w %.10f\n", area_u, area_vw);
  EXPECT_NEAR(fu.variance(), area_u, 1e-9);
  EXPECT_NEAR(fv.variance(), area_vw, 1e-9);
}

// the same identity for the Dryden shapes, whose area is exactly 1 (c = 2: 2/pi * pi/2; c = 1:
// int (1 + 3x^2)/(1 + x^2)^2 = pi)
TEST(ShapingFilter, DrydenVarianceIsTheAreaUnderItsSpectrum) {
  EXPECT_NEAR(SpectrumArea(DrydenShapeU()), 1.0, 1e-9);
  EXPECT_NEAR(SpectrumArea(DrydenShapeVW()), 1.0, 1e-9);
}

TEST(ShapingFilter, RejectsUnsupportedShapes) {
  EXPECT_THROW(ShapingFilter(RationalShape{{1.0}, {1.0}, 1.0}, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(ShapingFilter(RationalShape{{1.0, 1.0}, {1.0, 1.0}, 1.0}, 1, 1, 1),
               std::invalid_argument);
  EXPECT_THROW(ShapingFilter(DrydenShapeU(), 1, 0.0, 1), std::invalid_argument);
  EXPECT_THROW(ShapingFilter(DrydenShapeU(), 1, 1, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::wind
