#include "bench/stats/sobol.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/stats/stats.h"
#include "common/random_stream.h"

namespace deltabench::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ishigami's function with a = 7, b = 0.1 on x_i ~ U(-pi, pi)
constexpr double kA = 7.0;
constexpr double kB = 0.1;

double Ishigami(const std::vector<double>& u) {
  const double x1 = -kPi + 2.0 * kPi * u[0];
  const double x2 = -kPi + 2.0 * kPi * u[1];
  const double x3 = -kPi + 2.0 * kPi * u[2];
  const double s2 = std::sin(x2);
  return std::sin(x1) + kA * s2 * s2 + kB * std::pow(x3, 4) * std::sin(x1);
}

// the analytic indices of the Ishigami function from its variance decomposition
struct IshigamiIndices {
  double first[3];
  double total[3];
};

IshigamiIndices IshigamiAnalytic() {
  const double pi4 = std::pow(kPi, 4);
  const double pi8 = std::pow(kPi, 8);
  const double v = kA * kA / 8.0 + kB * pi4 / 5.0 + kB * kB * pi8 / 18.0 + 0.5;
  const double v1 = 0.5 * (1.0 + kB * pi4 / 5.0) * (1.0 + kB * pi4 / 5.0);
  const double v2 = kA * kA / 8.0;
  const double v13 = kB * kB * pi8 * (1.0 / 18.0 - 1.0 / 50.0);
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

// the values of f over the Saltelli design of n samples of d factors
template <class F>
std::vector<double> EvaluateDesign(std::int64_t n, int d, F f) {
  std::vector<std::vector<double>> a;
  std::vector<std::vector<double>> b;
  SobolMatrices(n, d, &a, &b);
  std::vector<double> y;
  for (const auto& p : SaltelliPoints(a, b)) y.push_back(f(p));
  return y;
}

SobolAnalysis IshigamiAnalysis(std::int64_t n, int resamples, std::uint64_t seed) {
  return EstimateSobol(EvaluateDesign(n, 3, Ishigami), n, 3, resamples, seed);
}

void ExpectSameBits(double x, double y) {
  EXPECT_EQ(0, std::memcmp(&x, &y, sizeof x)) << x << " vs " << y;
}

void ExpectSameAnalysis(const SobolAnalysis& x, const SobolAnalysis& y) {
  ASSERT_EQ(x.factors.size(), y.factors.size());
  for (std::size_t j = 0; j < x.factors.size(); ++j) {
    ExpectSameBits(x.factors[j].first, y.factors[j].first);
    ExpectSameBits(x.factors[j].first_lo, y.factors[j].first_lo);
    ExpectSameBits(x.factors[j].first_hi, y.factors[j].first_hi);
    ExpectSameBits(x.factors[j].total, y.factors[j].total);
    ExpectSameBits(x.factors[j].total_lo, y.factors[j].total_lo);
    ExpectSameBits(x.factors[j].total_hi, y.factors[j].total_hi);
  }
  EXPECT_EQ(x.used, y.used);
  ExpectSameBits(x.mean, y.mean);
  ExpectSameBits(x.variance, y.variance);
}

TEST(SobolTest, AnalyticIshigamiIndicesMatchTheLiterature) {
  const IshigamiIndices t = IshigamiAnalytic();
  EXPECT_NEAR(t.first[0], 0.3139, 5e-5);
  EXPECT_NEAR(t.first[1], 0.4424, 5e-5);
  EXPECT_NEAR(t.total[0], 0.5576, 5e-5);
  EXPECT_NEAR(t.total[1], 0.4424, 5e-5);
  EXPECT_NEAR(t.total[2], 0.2437, 5e-5);
}

TEST(SobolTest, IshigamiIndicesLieInTheirIntervals) {
  const IshigamiIndices t = IshigamiAnalytic();
  const SobolAnalysis s = IshigamiAnalysis(4096, 500, 11);
  ASSERT_EQ(s.factors.size(), 3u);
  EXPECT_EQ(s.samples, 4096);
  EXPECT_EQ(s.used, 4096);
  EXPECT_EQ(s.resamples, 500);
  EXPECT_DOUBLE_EQ(s.level, 0.95);
  // mean a/2 = 3.5 and variance V of the function
  EXPECT_NEAR(s.mean, 3.5, 0.05);
  const double v =
      kA * kA / 8.0 + kB * std::pow(kPi, 4) / 5.0 + kB * kB * std::pow(kPi, 8) / 18.0 + 0.5;
  EXPECT_NEAR(s.variance, v, 0.02 * v);
  for (std::size_t j = 0; j < 3; ++j) {
    const SobolIndex& f = s.factors[j];
    EXPECT_LE(f.first_lo, t.first[j]) << "S_" << j + 1 << " = " << f.first;
    EXPECT_GE(f.first_hi, t.first[j]) << "S_" << j + 1 << " = " << f.first;
    EXPECT_LE(f.total_lo, t.total[j]) << "ST_" << j + 1 << " = " << f.total;
    EXPECT_GE(f.total_hi, t.total[j]) << "ST_" << j + 1 << " = " << f.total;
    EXPECT_LE(f.first_lo, f.first);
    EXPECT_GE(f.first_hi, f.first);
    EXPECT_LE(f.total_lo, f.total);
    EXPECT_GE(f.total_hi, f.total);
    // and the estimates are close in absolute terms
    EXPECT_NEAR(f.first, t.first[j], 0.03);
    EXPECT_NEAR(f.total, t.total[j], 0.03);
  }
}

// The intervals' level, measured: R independent replications of the Ishigami analysis, each
// on its own pseudo-random design (A and B drawn i.i.d. uniform from RandomStream(r, ...),
// the sampling the bootstrap's resampling of the samples assumes; the Sobol sequence has
// no seed to replicate it with), n = 512 samples, 200 resamples. The model is Ishigami +
// 100, a metric whose mean lies far from zero next to its spread (sd 3.7), as an episode
// metric's does.
//
// The bounds. (1) Per index: the replications are independent, so the number K of them
// whose interval covers the analytic index is Binomial(R, 0.95) if the interval has its
// level: mean 0.95 R, sd s = sqrt(R 0.95 0.05). The test accepts |K - 0.95 R| <= 4 s (a
// normal tail of 6.3e-5, so all six indices S_1..S_3, ST_1..ST_3 pass by chance with
// probability 0.9996): with R = 500, s = 4.87, K in [456, 494], coverage 91.1 % to 98.9 %.
// (2) Per tail, pooled: an equal-tailed interval misses below with probability 0.025 and
// above with 0.025, so c_r, the number of the six indices whose truth lies below the
// interval of replication r, has mean 6 x 0.025 = 0.15; the c_r are independent across
// replications (the six indices of one replication are not), so their mean over R has
// the sd sd(c) / sqrt(R) with sd(c) measured from the c_r themselves, and the test
// accepts |mean(c) - 0.15| <= 4 sd(c) / sqrt(R); likewise above.
//
// Measured on this code: coverage 92.4 % to 94.8 % per index (the percentile interval of
// these skewed ratio estimators falls short of its level at moderate n: ST_1, whose
// estimator the x_3^4 term skews, is missed above in 4.6 % at n = 512 and in 5 % at
// n = 256); mean misses per replication 0.18 below and 0.21 above (sd 0.43 and 0.46).
// An interval whose lower end sits at the 5 % quantile: 0.33 below (bound 0.26), and S_1
// covered in 448 of 500. The offset: with f(B) centred on the mean the analysis of
// f + 100 is that of f to rounding; uncentred, V_j would gain 100 mean(f(AB^j) - f(A)) / n
// terms, of order 100 x 5 / sqrt(n) / V, about 1.6 in S_j.
TEST(SobolTest, BootstrapIntervalsCoverAtTheirLevel) {
  constexpr int kReplications = 500;
  constexpr std::int64_t kN = 512;
  constexpr int kResamples = 200;
  constexpr double kOffset = 100.0;
  const double r_count = kReplications;
  const IshigamiIndices t = IshigamiAnalytic();
  const double truth[6] = {t.first[0], t.first[1], t.first[2], t.total[0], t.total[1], t.total[2]};
  int covered[6] = {0, 0, 0, 0, 0, 0};
  double below_sum = 0.0;
  double below_sq = 0.0;
  double above_sum = 0.0;
  double above_sq = 0.0;
  for (int r = 0; r < kReplications; ++r) {
    RandomStream rng(static_cast<std::uint64_t>(r), 0x636f766572616765ULL);  // "coverage"
    std::vector<std::vector<double>> a(kN, std::vector<double>(3));
    std::vector<std::vector<double>> b(kN, std::vector<double>(3));
    for (std::int64_t i = 0; i < kN; ++i) {
      for (int j = 0; j < 3; ++j) a[i][j] = rng.Uniform();
      for (int j = 0; j < 3; ++j) b[i][j] = rng.Uniform();
    }
    std::vector<double> y;
    for (const auto& p : SaltelliPoints(a, b)) y.push_back(Ishigami(p) + kOffset);
    const SobolAnalysis s = EstimateSobol(y, kN, 3, kResamples, static_cast<std::uint64_t>(r));
    ASSERT_EQ(s.used, kN);
    if (r == 0) {
      // the indices are shares of Var f, which an offset does not change
      for (double& v : y) v -= kOffset;
      const SobolAnalysis plain = EstimateSobol(y, kN, 3, kResamples, 0);
      for (std::size_t j = 0; j < 3; ++j) {
        EXPECT_NEAR(s.factors[j].first, plain.factors[j].first, 1e-9) << "S_" << j + 1;
        EXPECT_NEAR(s.factors[j].first_lo, plain.factors[j].first_lo, 1e-9) << "S_" << j + 1;
        EXPECT_NEAR(s.factors[j].first_hi, plain.factors[j].first_hi, 1e-9) << "S_" << j + 1;
        EXPECT_NEAR(s.factors[j].total, plain.factors[j].total, 1e-9) << "ST_" << j + 1;
        EXPECT_NEAR(s.factors[j].total_lo, plain.factors[j].total_lo, 1e-9) << "ST_" << j + 1;
        EXPECT_NEAR(s.factors[j].total_hi, plain.factors[j].total_hi, 1e-9) << "ST_" << j + 1;
      }
    }
    int below = 0;
    int above = 0;
    for (std::size_t j = 0; j < 3; ++j) {
      const double lo[2] = {s.factors[j].first_lo, s.factors[j].total_lo};
      const double hi[2] = {s.factors[j].first_hi, s.factors[j].total_hi};
      for (std::size_t k = 0; k < 2; ++k) {
        const double x = truth[3 * k + j];
        below += x < lo[k] ? 1 : 0;
        above += x > hi[k] ? 1 : 0;
        covered[3 * k + j] += lo[k] <= x && x <= hi[k] ? 1 : 0;
      }
    }
    below_sum += below;
    below_sq += below * below;
    above_sum += above;
    above_sq += above * above;
  }
  const char* names[6] = {"S_1", "S_2", "S_3", "ST_1", "ST_2", "ST_3"};
  const double binomial_sd = std::sqrt(r_count * 0.95 * 0.05);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(covered[k], 0.95 * r_count, 4.0 * binomial_sd)
        << names[k] << ": covered in " << covered[k] << " of " << kReplications;
  }
  const double below_mean = below_sum / r_count;
  const double above_mean = above_sum / r_count;
  const double below_sd = std::sqrt(below_sq / r_count - below_mean * below_mean);
  const double above_sd = std::sqrt(above_sq / r_count - above_mean * above_mean);
  EXPECT_NEAR(below_mean, 6 * 0.025, 4.0 * below_sd / std::sqrt(r_count))
      << "indices below their interval per replication (sd " << below_sd << ")";
  EXPECT_NEAR(above_mean, 6 * 0.025, 4.0 * above_sd / std::sqrt(r_count))
      << "indices above their interval per replication (sd " << above_sd << ")";
}

TEST(SobolTest, IntervalsNarrowAsNGrows) {
  const SobolAnalysis small = IshigamiAnalysis(512, 300, 5);
  const SobolAnalysis large = IshigamiAnalysis(8192, 300, 5);
  for (std::size_t j = 0; j < 3; ++j) {
    const SobolIndex& s = small.factors[j];
    const SobolIndex& l = large.factors[j];
    // 16 times the samples: about a quarter of the width; ask for less than half
    EXPECT_LT(l.first_hi - l.first_lo, 0.5 * (s.first_hi - s.first_lo)) << "factor " << j;
    EXPECT_LT(l.total_hi - l.total_lo, 0.5 * (s.total_hi - s.total_lo)) << "factor " << j;
  }
}

TEST(SobolTest, LinearModelIndicesAreTheSharesOfTheCoefficients) {
  // f = sum c_j x_j, x_j ~ U(0, 1): S_j = ST_j = c_j^2 / sum c^2 (the var 1/12 cancels)
  const std::vector<double> c = {1.0, 2.0, 0.5, 3.0};
  double sum = 0.0;
  for (const double cj : c) sum += cj * cj;
  const auto f = [&](const std::vector<double>& u) {
    double v = 0.0;
    for (std::size_t j = 0; j < c.size(); ++j) v += c[j] * u[j];
    return v;
  };
  const std::int64_t n = 2048;
  const SobolAnalysis s = EstimateSobol(EvaluateDesign(n, 4, f), n, 4, 400, 3);
  EXPECT_NEAR(s.variance, sum / 12.0, 0.01 * sum / 12.0);
  for (std::size_t j = 0; j < c.size(); ++j) {
    const double share = c[j] * c[j] / sum;
    const SobolIndex& x = s.factors[j];
    EXPECT_NEAR(x.first, share, 0.02) << "factor " << j;
    EXPECT_NEAR(x.total, share, 0.01) << "factor " << j;
    EXPECT_LE(x.first_lo, share);
    EXPECT_GE(x.first_hi, share);
    EXPECT_LE(x.total_lo, share);
    EXPECT_GE(x.total_hi, share);
  }
}

TEST(SobolTest, FailedSamplesAreDroppedWhole) {
  const std::int64_t n = 1024;
  const int d = 3;
  const std::size_t stride = d + 2;
  std::vector<double> y = EvaluateDesign(n, d, Ishigami);
  // failures in different rows of three samples: an A row, an AB row, two values of one
  const std::vector<std::size_t> failed = {3, 100, 517};
  std::vector<double> kept;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    const bool drop = std::find(failed.begin(), failed.end(), i) != failed.end();
    for (std::size_t r = 0; r < stride; ++r) {
      if (!drop) kept.push_back(y[i * stride + r]);
    }
  }
  y[3 * stride + 0] = kNaN;
  y[100 * stride + 4] = std::numeric_limits<double>::infinity();
  y[517 * stride + 1] = kNaN;
  y[517 * stride + 2] = -std::numeric_limits<double>::infinity();
  const SobolAnalysis s = EstimateSobol(y, n, d, 300, 9);
  EXPECT_EQ(s.samples, n);
  EXPECT_EQ(s.used, n - 3);
  // the same analysis, to the bit, as on the design without those samples
  const SobolAnalysis ref = EstimateSobol(kept, n - 3, d, 300, 9);
  EXPECT_EQ(ref.used, n - 3);
  ExpectSameAnalysis(s, ref);
  const IshigamiIndices t = IshigamiAnalytic();
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(s.factors[j].first, t.first[j], 0.06);
    EXPECT_NEAR(s.factors[j].total, t.total[j], 0.06);
  }
}

TEST(SobolTest, UndefinedWithoutVariance) {
  // f constant: V = 0
  const std::vector<double> y(4 * 3, 2.0);
  const SobolAnalysis s = EstimateSobol(y, 4, 1, 10, 0);
  EXPECT_EQ(s.used, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.variance, 0.0);
  EXPECT_TRUE(std::isnan(s.factors[0].first));
  EXPECT_TRUE(std::isnan(s.factors[0].total_hi));
  // one sample left: nothing defined
  std::vector<double> z = {1.0, 2.0, 3.0, kNaN, 1.0, 1.0};
  const SobolAnalysis one = EstimateSobol(z, 2, 1, 10, 0);
  EXPECT_EQ(one.used, 1);
  EXPECT_TRUE(std::isnan(one.variance));
  EXPECT_TRUE(std::isnan(one.factors[0].first));
  EXPECT_TRUE(std::isnan(one.factors[0].first_lo));
}

TEST(SobolTest, SameSeedSameBytes) {
  const SobolAnalysis x = IshigamiAnalysis(1024, 200, 42);
  const SobolAnalysis y = IshigamiAnalysis(1024, 200, 42);
  ExpectSameAnalysis(x, y);
  // another seed changes the intervals only
  const SobolAnalysis z = IshigamiAnalysis(1024, 200, 43);
  ExpectSameBits(x.factors[0].first, z.factors[0].first);
  EXPECT_NE(x.factors[0].first_lo, z.factors[0].first_lo);
}

TEST(SobolTest, MatricesAreTheSobolSequenceAfterTheOrigin) {
  std::vector<std::vector<double>> a;
  std::vector<std::vector<double>> b;
  SobolMatrices(5, 1, &a, &b);
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), 5u);
  const double a0[] = {0.5, 0.75, 0.25, 0.375, 0.875};
  const double b0[] = {0.5, 0.25, 0.75, 0.375, 0.875};
  for (std::size_t i = 0; i < 5; ++i) {
    ASSERT_EQ(a[i].size(), 1u);
    EXPECT_EQ(a[i][0], a0[i]) << "row " << i;
    EXPECT_EQ(b[i][0], b0[i]) << "row " << i;
  }
  // every coordinate in (0, 1), and the same matrices every time
  std::vector<std::vector<double>> a2;
  std::vector<std::vector<double>> b2;
  SobolMatrices(1000, 4, &a, &b);
  SobolMatrices(1000, 4, &a2, &b2);
  EXPECT_EQ(a, a2);
  EXPECT_EQ(b, b2);
  for (const auto* m : {&a, &b}) {
    for (const auto& row : *m) {
      for (const double u : row) {
        EXPECT_GT(u, 0.0);
        EXPECT_LT(u, 1.0);
      }
    }
  }
}

TEST(SobolTest, SaltelliPointsFollowTheRowLayout) {
  const std::vector<std::vector<double>> a = {{1, 2, 3}, {4, 5, 6}};
  const std::vector<std::vector<double>> b = {{-1, -2, -3}, {-4, -5, -6}};
  const auto p = SaltelliPoints(a, b);
  ASSERT_EQ(p.size(), 2u * 5u);
  EXPECT_EQ(p[5 + 0], a[1]);
  EXPECT_EQ(p[5 + 1], b[1]);
  EXPECT_EQ(p[0 + 2], (std::vector<double>{-1, 2, 3}));
  EXPECT_EQ(p[0 + 3], (std::vector<double>{1, -2, 3}));
  EXPECT_EQ(p[5 + 4], (std::vector<double>{4, 5, -6}));
  EXPECT_THROW(SaltelliPoints(a, {b[0]}), std::invalid_argument);
  EXPECT_THROW(SaltelliPoints({{1, 2}, {3}}, {{1, 2}, {3, 4}}), std::invalid_argument);
}

TEST(SobolTest, BadArgumentsThrow) {
  const std::vector<double> y(4 * 5, 1.0);
  EXPECT_NO_THROW(EstimateSobol(y, 4, 3, 1, 0));
  EXPECT_THROW(EstimateSobol(y, 4, 2, 10, 0), std::invalid_argument);          // size mismatch
  EXPECT_THROW(EstimateSobol(y, 5, 3, 10, 0), std::invalid_argument);          // size mismatch
  EXPECT_THROW(EstimateSobol({1, 2, 3}, 1, 1, 10, 0), std::invalid_argument);  // n < 2
  EXPECT_THROW(EstimateSobol({}, 0, 1, 10, 0), std::invalid_argument);         // n < 2
  EXPECT_THROW(EstimateSobol(y, 10, 0, 10, 0), std::invalid_argument);         // D < 1
  EXPECT_THROW(EstimateSobol(y, 4, 3, 0, 0), std::invalid_argument);           // resamples < 1
  EXPECT_THROW(EstimateSobol(y, 4, 3, 10, 0, 1.0), std::invalid_argument);     // level
  std::vector<std::vector<double>> a;
  std::vector<std::vector<double>> b;
  EXPECT_THROW(SobolMatrices(1, 2, &a, &b), std::invalid_argument);
  EXPECT_THROW(SobolMatrices(8, 0, &a, &b), std::invalid_argument);
  EXPECT_THROW(SobolMatrices(8, 1834, &a, &b), std::invalid_argument);
  EXPECT_NO_THROW(SobolMatrices(2, 1833, &a, &b));
  EXPECT_THROW(SobolMatrices(8, 2, nullptr, &b), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::bench
