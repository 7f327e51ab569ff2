#include "bench/stats/stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/random_stream.h"

namespace deltabench::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t Bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

std::vector<double> NormalSample(RandomStream& rng, int n, double mean, double sigma) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = rng.Normal(mean, sigma);
  return v;
}

// ---------------------------------------------------------------- percentiles, summary

TEST(StatsQuantileTest, Type7OnSmallSetsMatchesHandValues) {
  // {1,2,3,4}: h = 3q; p5: h = 0.15 -> 1.15; p50: h = 1.5 -> 2.5; p95: h = 2.85 -> 3.85
  const Summary s = Summarize({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4);
  EXPECT_NEAR(s.p5, 1.15, 1e-15);
  EXPECT_DOUBLE_EQ(s.p50, 2.5);
  EXPECT_NEAR(s.p95, 3.85, 1e-15);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);

  // one value: every percentile is that value; std and interval undefined
  const Summary one = Summarize({7.0});
  EXPECT_EQ(one.count, 1);
  EXPECT_DOUBLE_EQ(one.p5, 7.0);
  EXPECT_DOUBLE_EQ(one.p50, 7.0);
  EXPECT_DOUBLE_EQ(one.p95, 7.0);
  EXPECT_DOUBLE_EQ(one.mean, 7.0);
  EXPECT_TRUE(std::isnan(one.stddev));
  EXPECT_TRUE(std::isnan(one.mean_ci.lo));
  EXPECT_TRUE(std::isnan(one.mean_ci.hi));

  // two values {1, 3}: h = q -> 1 + 2q
  const Summary two = Summarize({3.0, 1.0});
  EXPECT_NEAR(two.p5, 1.1, 1e-15);
  EXPECT_DOUBLE_EQ(two.p50, 2.0);
  EXPECT_NEAR(two.p95, 2.9, 1e-15);

  // 1..10: h = 9q; p5 -> 1.45, p95 -> 9.55, p50 -> 5.5
  const std::vector<double> ten = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_NEAR(Quantile(ten, 0.05), 1.45, 1e-14);
  EXPECT_NEAR(Quantile(ten, 0.95), 9.55, 1e-14);
  EXPECT_DOUBLE_EQ(Quantile(ten, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(Quantile(ten, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(ten, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(Quantile(ten, 1.0 / 9.0), 2.0);  // exactly on an order statistic
  EXPECT_THROW(Quantile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(Quantile(ten, 1.5), std::invalid_argument);
}

TEST(StatsSummaryTest, MeanStdAndTIntervalMatchHandValues) {
  // {1,2,3,4}: mean 2.5, s = sqrt(5/3), half = t(0.975, 3) s / 2 = 2.054260256760522
  const Summary s = Summarize({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.stddev, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(s.mean_ci.lo, 2.5 - 2.054260256760522, 1e-13);
  EXPECT_NEAR(s.mean_ci.hi, 2.5 + 2.054260256760522, 1e-13);
  EXPECT_DOUBLE_EQ(s.mean_ci.level, 0.95);

  // constant data: zero spread, degenerate interval
  const Summary c = Summarize({0.3, 0.3, 0.3});
  EXPECT_DOUBLE_EQ(c.stddev, 0.0);
  EXPECT_DOUBLE_EQ(c.mean_ci.lo, c.mean);
  EXPECT_DOUBLE_EQ(c.mean_ci.hi, c.mean);
  EXPECT_THROW(Summarize({1.0, 2.0}, 1.0), std::invalid_argument);
}

TEST(StatsSummaryTest, NanAndInfAreExcludedAndCounted) {
  const Summary s = Summarize({kNaN, 4.0, 1.0, kInf, 3.0, kNaN, 2.0, -kInf});
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.nan_count, 2);
  EXPECT_EQ(s.inf_count, 2);
  const Summary clean = Summarize({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(Bits(s.mean), Bits(clean.mean));
  EXPECT_EQ(Bits(s.stddev), Bits(clean.stddev));
  EXPECT_EQ(Bits(s.p95), Bits(clean.p95));
  EXPECT_EQ(Bits(s.mean_ci.hi), Bits(clean.mean_ci.hi));

  const Summary none = Summarize({kNaN, kNaN});
  EXPECT_EQ(none.count, 0);
  EXPECT_EQ(none.nan_count, 2);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.p50));
  const Summary empty = Summarize({});
  EXPECT_EQ(empty.count, 0);
  EXPECT_TRUE(std::isnan(empty.min));
}

TEST(StatsSummaryTest, ResultDoesNotDependOnOrder) {
  RandomStream rng(11, 1);
  std::vector<double> v = NormalSample(rng, 1001, 3.0, 2.0);
  v.push_back(-0.0);
  v.push_back(0.0);
  const Summary a = Summarize(v);
  std::vector<double> r(v.rbegin(), v.rend());
  std::swap(r[10], r[500]);
  const Summary b = Summarize(r);
  EXPECT_EQ(Bits(a.mean), Bits(b.mean));
  EXPECT_EQ(Bits(a.stddev), Bits(b.stddev));
  EXPECT_EQ(Bits(a.p5), Bits(b.p5));
  EXPECT_EQ(Bits(a.mean_ci.lo), Bits(b.mean_ci.lo));
  // compensated mean of a large offset series: exact to rounding
  std::vector<double> offset(1000);
  for (std::size_t i = 0; i < offset.size(); ++i) offset[i] = 1e9 + static_cast<double>(i % 10);
  EXPECT_DOUBLE_EQ(Summarize(offset).mean, 1e9 + 4.5);
  EXPECT_NEAR(Summarize(offset).stddev, std::sqrt(8.25 * 1000.0 / 999.0), 1e-9);
}

// ---------------------------------------------------------------- distributions

TEST(StatsDistributionTest, StudentTQuantileMatchesTables) {
  struct Row {
    double df;
    double t975;
  };
  const Row rows[] = {{1, 12.706204736}, {2, 4.302652730},   {5, 2.570581836},   {10, 2.228138852},
                      {30, 2.042272456}, {100, 1.983971519}, {1000, 1.962339081}};
  for (const Row& r : rows) {
    EXPECT_NEAR(StudentTQuantile(0.975, r.df), r.t975, 1e-8) << "df " << r.df;
    EXPECT_NEAR(StudentTQuantile(0.025, r.df), -r.t975, 1e-8) << "df " << r.df;
  }
  // 40-digit references (mpmath, inverse of the regularised incomplete beta)
  EXPECT_NEAR(StudentTQuantile(0.975, 3), 3.1824463052837096, 1e-14);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e5), 1.9599877075346096, 1e-14);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e7), 1.9599642217672055, 1e-14);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e9), 1.9599639869123255, 1e-14);
  EXPECT_NEAR(StudentTQuantile(1e-12, 10), -40.532096178662597, 1e-12);
  EXPECT_NEAR(StudentTQuantile(1e-12, 3), -10331.108244292486, 1e-8);
  EXPECT_NEAR(StudentTQuantile(1e-12, 1e7), -7.0344927035261599, 1e-13);
  EXPECT_DOUBLE_EQ(StudentTQuantile(0.5, 7), 0.0);
  EXPECT_EQ(StudentTQuantile(1.0, 7), kInf);
  // beyond the double range: (c v^((v-1)/2) / q)^(1/v) ~ 1e600 for v = 0.5, q = 1e-300
  EXPECT_EQ(StudentTQuantile(1e-300, 0.5), -kInf);
  EXPECT_THROW(StudentTQuantile(0.9, 0.0), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(1.1, 5.0), std::invalid_argument);
}

TEST(StatsDistributionTest, StudentTCdfMatchesClosedForms) {
  // df 1: 1/2 + atan(t)/pi; df 2: 1/2 + t / (2 sqrt(2 + t^2));
  // df 3: 1/2 + (t/sqrt3 / (1 + t^2/3) + atan(t/sqrt3)) / pi;
  // df 4 quantile: t = sign 2 sqrt(cos(acos(sqrt(al))/3)/sqrt(al) - 1), al = 4p(1-p)
  const double pi = std::acos(-1.0);
  double worst = 0.0;
  for (double t = -30.0; t <= 30.0; t += 0.37) {
    const double c1 = 0.5 + std::atan(t) / pi;
    const double c2 = 0.5 + t / (2.0 * std::sqrt(2.0 + t * t));
    const double u = t / std::sqrt(3.0);
    const double c3 = 0.5 + (u / (1.0 + u * u) + std::atan(u)) / pi;
    worst = std::max(worst, std::fabs(StudentTCdf(t, 1) - c1));
    worst = std::max(worst, std::fabs(StudentTCdf(t, 2) - c2));
    worst = std::max(worst, std::fabs(StudentTCdf(t, 3) - c3));
  }
  EXPECT_LT(worst, 1e-15);
  for (double p : {0.001, 0.025, 0.3, 0.6, 0.975, 0.9999}) {
    const double al = 4.0 * p * (1.0 - p);
    const double q = std::cos(std::acos(std::sqrt(al)) / 3.0) / std::sqrt(al);
    const double t4 = (p < 0.5 ? -2.0 : 2.0) * std::sqrt(q - 1.0);
    EXPECT_NEAR(StudentTQuantile(p, 4), t4, 1e-12 * std::max(1.0, std::fabs(t4))) << p;
  }
  // round trip in the far tails keeps relative accuracy
  for (double df : {0.2, 1.01, 1.5, 3.0, 7.0, 25.0, 400.0, 1e6}) {
    for (double p : {1e-30, 1e-15, 1e-8, 0.01, 0.2}) {
      const double t = StudentTQuantile(p, df);
      EXPECT_NEAR(StudentTCdf(t, df) / p, 1.0, 1e-13) << df << " " << p;
    }
  }
}

TEST(StatsDistributionTest, NormalQuantileIsAccurate) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540, 1e-10);
  EXPECT_NEAR(NormalQuantile(0.995), 2.575829303549, 1e-10);
  EXPECT_NEAR(NormalQuantile(0.975), 1.9599639845400542, 1e-15);
  EXPECT_NEAR(NormalQuantile(0.025), -1.9599639845400542, 1e-15);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.3613409024040562, 1e-13);
  EXPECT_DOUBLE_EQ(NormalQuantile(0.5), 0.0);
  EXPECT_EQ(NormalQuantile(0.0), -kInf);
  // far tails (40-digit root of Phi(x) = p, mpmath)
  EXPECT_NEAR(NormalQuantile(1e-20), -9.2623400897984075737, 1e-14);
  EXPECT_NEAR(NormalQuantile(1e-100), -21.273453560965324295, 1e-14);
  EXPECT_NEAR(NormalQuantile(1e-300), -37.047096299361199237, 1e-13);
  // inverse of the erfc-based Phi: Phi(x)/p - 1 is bounded by x^2 ulp (the condition
  // number of Phi at x is about x^2)
  for (double p : {1e-300, 1e-100, 1e-20, 1e-5, 0.02425, 0.1, 0.4, 0.5 + 1e-9, 0.8, 0.99}) {
    const double x = NormalQuantile(p);
    EXPECT_NEAR(NormalCdf(x) / p, 1.0, 4e-16 * std::max(4.0, x * x)) << p;
  }
  EXPECT_THROW(NormalQuantile(-0.1), std::invalid_argument);
}

TEST(StatsDistributionTest, StudentTCdfMatchesReferenceTails) {
  // 40-digit references (mpmath, 0.5 betainc(df/2, 1/2, 0, df/(df + t^2))): huge df near
  // the mode, where a plain continued fraction loses ~7 digits; a non-integer df below 1
  EXPECT_NEAR(StudentTCdf(-2.0, 1e7), 0.022750145445921476639790414120223, 5e-16);
  EXPECT_NEAR(StudentTCdf(2.0, 1e7), 1.0 - 0.022750145445921476639790414120223, 1e-15);
  EXPECT_NEAR(StudentTCdf(-3.0, 0.5), 0.18365407799297172409924286433064, 1e-15);
}

TEST(StatsDistributionTest, StudentTEdgeCases) {
  // df beyond 1/epsilon and infinite df are the normal
  EXPECT_DOUBLE_EQ(StudentTCdf(-2.0, kInf), NormalCdf(-2.0));
  EXPECT_DOUBLE_EQ(StudentTCdf(-2.0, 1e300), NormalCdf(-2.0));
  EXPECT_DOUBLE_EQ(StudentTQuantile(0.975, kInf), NormalQuantile(0.975));
  EXPECT_DOUBLE_EQ(StudentTQuantile(0.975, 1e300), NormalQuantile(0.975));
  EXPECT_EQ(StudentTQuantile(0.0, 7), -kInf);
  EXPECT_EQ(StudentTQuantile(0.0, 0.5), -kInf);
  EXPECT_EQ(StudentTQuantile(1.0, 0.5), kInf);
  EXPECT_EQ(StudentTCdf(-kInf, 3), 0.0);
  EXPECT_EQ(StudentTCdf(kInf, 3), 1.0);
  EXPECT_DOUBLE_EQ(StudentTCdf(0.0, 3), 0.5);
  EXPECT_TRUE(std::isnan(StudentTQuantile(kNaN, 3)));
  EXPECT_TRUE(std::isnan(StudentTCdf(kNaN, 3)));
  EXPECT_THROW(StudentTCdf(1.0, kNaN), std::invalid_argument);
  EXPECT_THROW(StudentTCdf(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(0.5, kNaN), std::invalid_argument);
  EXPECT_THROW(StudentTQuantile(-0.1, 5.0), std::invalid_argument);
}

TEST(StatsDistributionTest, NormalEdgeCases) {
  EXPECT_EQ(NormalQuantile(1.0), kInf);
  EXPECT_TRUE(std::isnan(NormalQuantile(kNaN)));
  EXPECT_THROW(NormalQuantile(1.1), std::invalid_argument);
  EXPECT_NEAR(NormalCdf(-2.0), 0.022750131948179207200282637166533, 1e-17);
  EXPECT_EQ(NormalCdf(-kInf), 0.0);
  EXPECT_EQ(NormalCdf(kInf), 1.0);
  EXPECT_TRUE(std::isnan(NormalCdf(kNaN)));
}

// ---------------------------------------------------------------- coverage

TEST(StatsCoverageTest, TIntervalCoversTheMeanAtNominalRate) {
  // 2000 replications of n = 20 draws of N(5, 2^2)
  RandomStream rng(2024, 7);
  int covered = 0;
  const int reps = 2000;
  for (int r = 0; r < reps; ++r) {
    const Summary s = Summarize(NormalSample(rng, 20, 5.0, 2.0));
    if (s.mean_ci.Contains(5.0)) ++covered;
  }
  const double coverage = static_cast<double>(covered) / reps;
  std::printf("[ figure ] t-interval coverage n=20, 2000 reps: %.4f\n", coverage);
  EXPECT_NEAR(coverage, 0.95, 0.015);
}

TEST(StatsCoverageTest, BootstrapIntervalsCoverSlightlyBelowNominalAtSmallN) {
  RandomStream rng(2025, 7);
  int covered_pct = 0;
  int covered_bca = 0;
  const int reps = 2000;
  for (int r = 0; r < reps; ++r) {
    const std::vector<double> x = NormalSample(rng, 20, 5.0, 2.0);
    const auto seed = static_cast<std::uint64_t>(r);
    if (BootstrapMeanCI(x, 0.95, 1000, seed, BootstrapMethod::kPercentile).Contains(5.0)) {
      ++covered_pct;
    }
    if (BootstrapMeanCI(x, 0.95, 1000, seed, BootstrapMethod::kBca).Contains(5.0)) {
      ++covered_bca;
    }
  }
  const double pct = static_cast<double>(covered_pct) / reps;
  const double bca = static_cast<double>(covered_bca) / reps;
  std::printf("[ figure ] bootstrap coverage n=20, B=1000, 2000 reps: percentile %.4f BCa %.4f\n",
              pct, bca);
  // the bootstrap ignores the t correction (sqrt((n-1)/n) and z instead of t): ~93 %
  EXPECT_GT(pct, 0.90);
  EXPECT_LT(pct, 0.955);
  EXPECT_GT(bca, 0.90);
  EXPECT_LT(bca, 0.955);
}

TEST(StatsCoverageTest, BootstrapIsDeterministicAndCloseToTAtLargeN) {
  RandomStream rng(5, 5);
  const std::vector<double> x = NormalSample(rng, 400, 1.0, 0.5);
  const Interval a = BootstrapMeanCI(x, 0.95, 2000, 99);
  const Interval b = BootstrapMeanCI(x, 0.95, 2000, 99);
  const Interval c = BootstrapMeanCI(x, 0.95, 2000, 100);
  EXPECT_EQ(Bits(a.lo), Bits(b.lo));
  EXPECT_EQ(Bits(a.hi), Bits(b.hi));
  EXPECT_NE(Bits(a.lo), Bits(c.lo));
  const Summary s = Summarize(x);
  const double half = 0.5 * (s.mean_ci.hi - s.mean_ci.lo);
  EXPECT_NEAR(a.lo, s.mean_ci.lo, 0.1 * half);
  EXPECT_NEAR(a.hi, s.mean_ci.hi, 0.1 * half);
  EXPECT_TRUE(std::isnan(BootstrapMeanCI({1.0}, 0.95, 100, 1).lo));
  EXPECT_THROW(BootstrapMeanCI(x, 0.95, 1, 1), std::invalid_argument);
}

TEST(StatsCoverageTest, WilsonIntervalValuesAndExactCoverage) {
  // hand formula, z = 1.959963984540054: 5 of 100 -> [0.021543679154368, 0.111750469231919]
  const Interval w = WilsonInterval(5, 100);
  EXPECT_NEAR(w.lo, 0.021543679154367973, 1e-14);
  EXPECT_NEAR(w.hi, 0.11175046923191914, 1e-14);
  EXPECT_DOUBLE_EQ(WilsonInterval(0, 20).lo, 0.0);
  EXPECT_NEAR(WilsonInterval(0, 20).hi, 0.16112515805281935, 1e-14);
  EXPECT_DOUBLE_EQ(WilsonInterval(20, 20).hi, 1.0);
  EXPECT_NEAR(WilsonInterval(20, 20).lo, 0.8388748419471808, 1e-14);
  EXPECT_DOUBLE_EQ(WilsonInterval(0, 0).lo, 0.0);
  EXPECT_DOUBLE_EQ(WilsonInterval(0, 0).hi, 1.0);
  EXPECT_THROW(WilsonInterval(3, 2), std::invalid_argument);

  // exact coverage: sum of binomial probabilities of the k whose interval holds p
  const auto coverage = [](double p, int n) {
    double cov = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double log_pmf = std::lgamma(n + 1.0) - std::lgamma(k + 1.0) -
                             std::lgamma(n - k + 1.0) + k * std::log(p) + (n - k) * std::log1p(-p);
      if (WilsonInterval(k, n).Contains(p)) cov += std::exp(log_pmf);
    }
    return cov;
  };
  const double c1 = coverage(0.05, 100);
  std::printf("[ figure ] Wilson exact coverage p=0.05 n=100: %.4f\n", c1);
  EXPECT_NEAR(c1, 0.96589, 1e-4);  // independent computation (Python, math.comb)
  EXPECT_NEAR(coverage(0.2, 50), 0.95070, 1e-4);

  // and by simulation of failure counts with the project's RNG
  RandomStream rng(77, 3);
  int covered = 0;
  for (int r = 0; r < 2000; ++r) {
    int k = 0;
    for (int i = 0; i < 100; ++i) k += rng.Uniform() < 0.05 ? 1 : 0;
    if (WilsonInterval(k, 100).Contains(0.05)) ++covered;
  }
  const double sim = covered / 2000.0;
  std::printf("[ figure ] Wilson simulated coverage p=0.05 n=100, 2000 reps: %.4f\n", sim);
  EXPECT_NEAR(sim, c1, 0.015);
}

// ---------------------------------------------------------------- Wilcoxon

TEST(StatsWilcoxonTest, ExactPValuesOfSmallCases) {
  // n = 5 all positive: W+ = 15, P(W+ >= 15) = 1/32, two-sided 1/16
  const WilcoxonResult r = WilcoxonSignedRank({0.5, 1.2, 2.0, 3.1, 0.7});
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 15.0);
  EXPECT_DOUBLE_EQ(r.w_minus, 0.0);
  EXPECT_DOUBLE_EQ(r.p_value, 0.0625);
  // all negative: same p
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({-0.5, -1.2, -2.0, -3.1, -0.7}).p_value, 0.0625);
  // brute-force enumeration of the 2^n sign patterns (Python):
  // n = 10, W+ = 8 -> 0.048828125; n = 12, W+ = 20 -> 0.1513671875; n = 10, W+ = 27 -> 1
  EXPECT_DOUBLE_EQ(WilcoxonExactPValue(10, 8), 0.048828125);
  EXPECT_DOUBLE_EQ(WilcoxonExactPValue(10, 55 - 8), 0.048828125);
  EXPECT_DOUBLE_EQ(WilcoxonExactPValue(12, 20), 0.1513671875);
  EXPECT_DOUBLE_EQ(WilcoxonExactPValue(10, 27), 1.0);
  // ranks from data: d = {1, -2, 3, 4, 5, 6, 7, -8, 9, 10}: W- = 10 -> 2 P(W <= 10)
  const WilcoxonResult s = WilcoxonSignedRank({1, -2, 3, 4, 5, 6, 7, -8, 9, 10});
  EXPECT_DOUBLE_EQ(s.w_minus, 10.0);
  EXPECT_DOUBLE_EQ(s.p_value, WilcoxonExactPValue(10, 10));
  EXPECT_NEAR(WilcoxonExactPValue(10, 10), 0.083984375, 1e-15);  // 43/512
}

TEST(StatsWilcoxonTest, NormalApproximationAgreesWithExactAtLargerN) {
  double worst = 0.0;
  // the approximation with continuity correction is off by up to ~3e-3 near p = 0.4 at
  // n = 50 (exact 0.40426 vs 0.40100 at W+ = 550) and overstates far tails (2.5e-5 vs
  // 8.4e-6 at W+ = 200)
  for (int w = 150; w <= 637; ++w) {
    const double exact = WilcoxonExactPValue(50, w);
    const double normal = WilcoxonNormalPValue(50, w);
    worst = std::max(worst, std::fabs(exact - normal));
  }
  std::printf("[ figure ] Wilcoxon n=50 |exact - normal approx| max: %.2e\n", worst);
  EXPECT_LT(worst, 4e-3);
  EXPECT_NEAR(WilcoxonNormalPValue(50, 400), WilcoxonExactPValue(50, 400), 1e-3);
  // n > 50 switches to the approximation
  std::vector<double> d(60);
  for (int i = 0; i < 60; ++i) d[static_cast<std::size_t>(i)] = (i % 3 == 0 ? -1.0 : 1.0) * (i + 1);
  const WilcoxonResult r = WilcoxonSignedRank(d);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.p_value, WilcoxonNormalPValue(60, r.w_plus));
}

TEST(StatsWilcoxonTest, TiesAndZerosUseTheCorrectedNormalApproximation) {
  // d = {1, 1, -0.5, 1, 1}: |d| ranks 0.5 -> 1, the four 1s -> 3.5; W+ = 14, W- = 1;
  // mean 7.5, var = 5*6*11/24 - (4^3 - 4)/48 = 12.5; z = (6.5 - 0.5)/sqrt(12.5)
  const WilcoxonResult r = WilcoxonSignedRank({1, 1, -0.5, 1, 1});
  EXPECT_TRUE(r.ties);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 14.0);
  EXPECT_DOUBLE_EQ(r.w_minus, 1.0);
  EXPECT_NEAR(r.z, 1.697056274847714, 1e-14);
  EXPECT_NEAR(r.p_value, 0.08968602177036465, 1e-14);
  // zeros dropped before ranking: same as without them, but no exact path
  const WilcoxonResult z = WilcoxonSignedRank({0.0, 0.5, 1.2, 0.0, 2.0, 3.1, 0.7});
  EXPECT_EQ(z.zeros, 2);
  EXPECT_EQ(z.n, 5);
  EXPECT_FALSE(z.exact);
  EXPECT_DOUBLE_EQ(z.w_plus, 15.0);
  EXPECT_NEAR(z.p_value, std::erfc((7.5 - 0.5) / std::sqrt(13.75) / std::sqrt(2.0)), 1e-15);
  // nothing to rank
  EXPECT_TRUE(std::isnan(WilcoxonSignedRank({0.0, 0.0}).p_value));
  EXPECT_THROW(WilcoxonSignedRank({1.0, kNaN}), std::invalid_argument);
}

TEST(StatsWilcoxonTest, NullDataGivesNominalRejectionRate) {
  const int reps = 1000;
  for (int n : {20, 80}) {
    RandomStream rng(31, static_cast<std::uint64_t>(n));
    int rejected = 0;
    for (int r = 0; r < reps; ++r) {
      if (WilcoxonSignedRank(NormalSample(rng, n, 0.0, 1.0)).p_value < 0.05) ++rejected;
    }
    const double rate = static_cast<double>(rejected) / reps;
    std::printf("[ figure ] Wilcoxon null n=%d: fraction p < 0.05 = %.4f\n", n, rate);
    EXPECT_NEAR(rate, 0.05, 0.02) << n;
  }
}

// ---------------------------------------------------------------- paired comparison

TEST(StatsCompareTest, HandCheckedPairedFigures) {
  // d = a - b = {1, 1, -0.5, 1, 1}: mean 0.7, s = sqrt(0.45), half = t(0.975,4) s / sqrt5
  const std::vector<double> a = {10, 12, 9, 11, 13, kNaN};
  const std::vector<double> b = {9, 11, 9.5, 10, 12, 1.0};
  const PairedComparison c = Compare(a, b);
  EXPECT_EQ(c.pairs, 5);
  EXPECT_EQ(c.dropped, 1);
  EXPECT_EQ(c.improved, 4);
  EXPECT_EQ(c.worsened, 1);
  EXPECT_EQ(c.tied, 0);
  EXPECT_DOUBLE_EQ(c.mean_a, 11.0);
  EXPECT_DOUBLE_EQ(c.mean_b, 10.3);
  EXPECT_NEAR(c.mean_difference, 0.7, 1e-15);
  EXPECT_NEAR(c.difference_ci.lo, 0.7 - 0.83293353155933958, 1e-13);
  EXPECT_NEAR(c.difference_ci.hi, 0.7 + 0.83293353155933958, 1e-13);
  EXPECT_NEAR(c.t_p_value, 0.079959646545581739, 1e-13);  // t = 2.3333, df 4
  EXPECT_NEAR(c.relative_improvement, 0.7 / 11.0, 1e-15);
  EXPECT_TRUE(c.relative_ci.Contains(c.relative_improvement));
  EXPECT_NEAR(c.wilcoxon.p_value, 0.08968602177036465, 1e-14);
  EXPECT_THROW(Compare({1.0}, {1.0, 2.0}), std::invalid_argument);

  // same seed, same bytes
  const PairedComparison again = Compare(a, b);
  EXPECT_EQ(Bits(again.relative_ci.lo), Bits(c.relative_ci.lo));
  EXPECT_EQ(Bits(again.relative_ci.hi), Bits(c.relative_ci.hi));
}

TEST(StatsCompareTest, RelativeImprovementIntervalCoverage) {
  // a ~ N(10, 1), b = 0.8 a + N(0, 0.5^2) + 0.5: true 1 - E b / E a = 1 - 8.5/10 = 0.15
  RandomStream rng(404, 1);
  const int reps = 1000;
  int covered = 0;
  int covered_diff = 0;
  CompareOptions options;
  options.resamples = 1000;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> a(30);
    std::vector<double> b(30);
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i] = rng.Normal(10.0, 1.0);
      b[i] = 0.8 * a[i] + rng.Normal(0.5, 0.5);
    }
    options.seed = static_cast<std::uint64_t>(r);
    const PairedComparison c = Compare(a, b, options);
    if (c.relative_ci.Contains(0.15)) ++covered;
    if (c.difference_ci.Contains(1.5)) ++covered_diff;
  }
  const double cov = static_cast<double>(covered) / reps;
  const double cov_diff = static_cast<double>(covered_diff) / reps;
  std::printf("[ figure ] paired n=30, 1000 reps: ratio BCa coverage %.4f, diff t coverage %.4f\n",
              cov, cov_diff);
  EXPECT_NEAR(cov_diff, 0.95, 0.02);
  EXPECT_GT(cov, 0.91);
  EXPECT_LT(cov, 0.97);
}

// ---------------------------------------------------------------- streaming

TEST(StatsStreamingTest, MergeEqualsSinglePassAndIsBitReproducible) {
  RandomStream rng(8, 8);
  const std::vector<double> x = NormalSample(rng, 100000, 0.31, 0.02);

  StreamingMoments single;
  for (double v : x) single.Add(v);
  const Summary exact = Summarize(x);

  const auto sharded = [&x]() {
    // 7 uneven shards, merged in shard order
    const std::size_t cuts[] = {0, 3, 1000, 1001, 25000, 60000, 99999, 100000};
    StreamingMoments total;
    for (std::size_t s = 0; s + 1 < std::size(cuts); ++s) {
      StreamingMoments shard;
      for (std::size_t i = cuts[s]; i < cuts[s + 1]; ++i) shard.Add(x[i]);
      total.Merge(shard);
    }
    return total;
  };
  const StreamingMoments merged = sharded();
  EXPECT_EQ(merged.count(), 100000);
  EXPECT_NEAR(merged.mean(), single.mean(), 1e-12 * std::fabs(single.mean()));
  EXPECT_NEAR(merged.variance(), single.variance(), 1e-12 * single.variance());
  EXPECT_NEAR(merged.mean(), exact.mean, 1e-12 * std::fabs(exact.mean));
  EXPECT_NEAR(merged.stddev(), exact.stddev, 1e-12 * exact.stddev);
  EXPECT_DOUBLE_EQ(merged.min(), exact.min);
  EXPECT_DOUBLE_EQ(merged.max(), exact.max);
  EXPECT_NEAR(merged.MeanCI().lo, exact.mean_ci.lo, 1e-12);
  std::printf("[ figure ] streaming vs exact: mean rel %.2e, std rel %.2e\n",
              std::fabs(merged.mean() - exact.mean) / exact.mean,
              std::fabs(merged.stddev() - exact.stddev) / exact.stddev);

  const StreamingMoments again = sharded();
  EXPECT_EQ(Bits(again.mean()), Bits(merged.mean()));
  EXPECT_EQ(Bits(again.variance()), Bits(merged.variance()));

  // empty accumulators are neutral; NaN and inf are counted, not used
  StreamingMoments with_gaps;
  with_gaps.Merge(StreamingMoments());
  with_gaps.Merge(single);
  with_gaps.Add(kNaN);
  with_gaps.Add(-kInf);
  EXPECT_EQ(with_gaps.count(), single.count());
  EXPECT_EQ(with_gaps.nan_count(), 1);
  EXPECT_EQ(with_gaps.inf_count(), 1);
  EXPECT_EQ(Bits(with_gaps.mean()), Bits(single.mean()));
  EXPECT_TRUE(std::isnan(StreamingMoments().mean()));
  StreamingMoments one;
  one.Add(2.0);
  EXPECT_TRUE(std::isnan(one.variance()));
}

// ---------------------------------------------------------------- formatting

TEST(StatsFormatTest, MeanAndIntervalForTables) {
  EXPECT_EQ(FormatMeanCI(12.34, {11.81, 12.93, 0.95}, 3), "12.3 [11.8, 12.9]");
  EXPECT_EQ(FormatMeanCI(9.996, {9.5, 10.5, 0.95}, 3), "10.0 [9.5, 10.5]");
  EXPECT_EQ(FormatMeanCI(0.01234, {-0.004, 0.03}, 2), "0.012 [-0.004, 0.030]");
  EXPECT_EQ(FormatMeanCI(0.01, {-0.004, 0.03}, 1), "0.01 [0.00, 0.03]");
  EXPECT_EQ(FormatMeanCI(1.234e9, {1.1e9, 1.3e9}, 3), "1.23e+09 [1.10e+09, 1.30e+09]");
  EXPECT_EQ(FormatMeanCI(0.0, {-0.2, 0.3}, 2), "0.00 [-0.20, 0.30]");
  EXPECT_EQ(FormatMeanCI(4.5, Interval{}, 2), "4.5 [nan, nan]");
  EXPECT_EQ(FormatSignificant(123456.0, 3), "123000");
  EXPECT_EQ(FormatSignificant(-0.0001234, 2), "-0.00012");
  EXPECT_EQ(FormatSignificant(0.0, 3), "0.00");
  EXPECT_EQ(FormatSignificant(kNaN, 3), "nan");
  EXPECT_EQ(FormatSignificant(-kInf, 3), "-inf");
  EXPECT_THROW(FormatSignificant(1.0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace deltabench::bench
