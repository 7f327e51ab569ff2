#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/random_stream.h"

/// Statistics of Monte Carlo batches and sweeps: summaries with confidence intervals,
/// bootstrap intervals, the Wilson interval of a failure rate, paired comparisons of two
/// controllers flown on the same episodes (common random numbers), a mergeable streaming
/// accumulator, and number formatting for tables.
///
/// Everything here is deterministic: no global generator; resampling draws from a
/// RandomStream (common/random_stream.h) keyed by the seed the caller passes.
///
/// Which to use for published numbers: `Summarize` on the full per-episode column
/// (read back from episodes.csv). It sorts before it sums, so its result depends only on
/// the multiset of values, never on their order, the number of workers or the shard
/// layout: the same seeds give the same bytes. `StreamingMoments` keeps O(1) memory and
/// merges across shards (Chan et al.), but a floating-point merge depends on how the
/// values were split and in which order shards are merged; use it for progress displays
/// and for series too long to keep, and when its results are written, merge the shards
/// in a fixed order (shard 0, 1, 2, ...) so that repeated runs give identical bytes.
///
/// Undefined quantities (the mean of nothing, the standard deviation of one value, ...)
/// are quiet NaN, never a made-up number.
namespace deltabench::bench {

/// A two-sided confidence interval [lo, hi] at confidence `level` (e.g. 0.95).
/// lo and hi are NaN when the interval is undefined (too few values).
struct Interval {
  double lo{std::numeric_limits<double>::quiet_NaN()};
  double hi{std::numeric_limits<double>::quiet_NaN()};
  double level{0.95};  // confidence level in (0, 1)

  /// True when lo <= x <= hi (false when the interval is undefined).
  [[nodiscard]] bool Contains(double x) const { return lo <= x && x <= hi; }
};

/// Compensated (Neumaier) summation: the sum of many doubles to about one rounding.
class CompensatedSum {
 public:
  void Add(double x);
  [[nodiscard]] double value() const { return s_ + c_; }

 private:
  double s_{0.0};
  double c_{0.0};
};

/// A uniform index in [0, n) from `rng` without modulo bias (n >= 1): what the bootstrap
/// resamples with.
std::size_t UniformIndex(RandomStream& rng, std::size_t n);

/// Robustness summary of one per-episode metric.
struct Summary {
  std::int64_t count{0};      // finite values used
  std::int64_t nan_count{0};  // NaN values, excluded from everything below
  std::int64_t inf_count{0};  // +-inf values, excluded from everything below
  double mean{std::numeric_limits<double>::quiet_NaN()};
  double stddev{std::numeric_limits<double>::quiet_NaN()};  // sample (n - 1); NaN if n < 2
  double min{std::numeric_limits<double>::quiet_NaN()};
  double max{std::numeric_limits<double>::quiet_NaN()};
  double p5{std::numeric_limits<double>::quiet_NaN()};  // type-7 percentiles, see Quantile
  double p50{std::numeric_limits<double>::quiet_NaN()};
  double p95{std::numeric_limits<double>::quiet_NaN()};
  Interval mean_ci;  // Student-t interval of the mean; undefined if n < 2
};

/// Standard normal cumulative distribution Phi(x) = P(Z <= x), from Boost.Math's erfc
/// evaluated in long double: within 1 ulp in both tails. NaN gives NaN, -inf 0, +inf 1.
double NormalCdf(double x);

/// Standard normal quantile Phi^-1(p) for p in [0, 1] (p = 0 gives -inf, p = 1 gives
/// +inf, NaN gives NaN), from Boost.Math's inverse erfc evaluated in long double and
/// rounded once: correctly rounded to double except within 1e-3 ulp of a rounding tie
/// (checked against 50-digit references for p from 1e-323 to 1 - 1e-16). Throws
/// std::invalid_argument if p is outside [0, 1].
double NormalQuantile(double p);

/// Student-t cumulative distribution P(T <= t) for `df` > 0 degrees of freedom (not
/// necessarily an integer; above 1/epsilon, +inf included, it is the normal), from
/// Boost.Math's regularised incomplete beta function I_x(df/2, 1/2), x = df / (df + t^2),
/// evaluated in long double. Each tail is computed directly, so small tail probabilities
/// keep their relative accuracy (within about 1 ulp). NaN t gives NaN. Throws
/// std::invalid_argument if df <= 0 or is NaN.
double StudentTCdf(double t, double df);

/// Student-t quantile: the t with P(T <= t) = p, for p in [0, 1] and df > 0 (not
/// necessarily an integer; +inf gives the normal quantile), from Boost.Math's inverse
/// incomplete beta function evaluated in long double and rounded once: correctly
/// rounded to double except near rounding ties (checked against 50-digit references for
/// df from 0.2 to 1e9 and p down to 1e-30). p = 0 gives -inf, p = 1 +inf, NaN gives NaN;
/// +-inf also where the quantile exceeds the double range (df < 1, tiny p). Throws
/// std::invalid_argument if p is outside [0, 1] or df <= 0 or is NaN.
double StudentTQuantile(double p, double df);

/// Sample quantile of `sorted` (ascending, finite, non-empty) at probability q in
/// [0, 1], by linear interpolation between order statistics ("type 7" of Hyndman & Fan,
/// the default of numpy.quantile and R's quantile): with h = (n - 1) q, j = floor(h),
/// Q(q) = x[j] + (h - j) (x[j+1] - x[j]) (0-based x; Q = x[n-1] when j = n - 1).
/// Throws std::invalid_argument if `sorted` is empty or q is outside [0, 1].
double Quantile(const std::vector<double>& sorted, double q);

/// Summary of one metric over a batch. NaN and +-inf values are excluded and counted
/// (nan_count, inf_count): a diverged episode belongs in the failure rate, not in a mean.
/// -0.0 is treated as +0.0. Mean and variance are compensated (Neumaier) sums over the
/// sorted values, so the result depends only on the multiset of values. The interval is
/// mean +- t_{(1+level)/2, n-1} s / sqrt(n). Throws std::invalid_argument if level is not
/// in (0, 1).
Summary Summarize(std::vector<double> values, double level = 0.95);

/// How a bootstrap turns its replicates into an interval.
enum class BootstrapMethod {
  /// Quantiles (type 7) of the replicates at (1 - level)/2 and (1 + level)/2.
  kPercentile,
  /// Bias-corrected and accelerated (Efron 1987): bias z0 = Phi^-1(fraction of
  /// replicates below the estimate, ties counted half), acceleration a from the
  /// jackknife; the percentile levels become Phi(z0 + (z0 + z)/(1 - a (z0 + z))).
  kBca,
};

/// Bootstrap confidence interval of the mean of the finite values (NaN and +-inf are
/// dropped): `resamples` resamples of size n drawn with replacement, indices uniform
/// without modulo bias from RandomStream(seed, kBootstrapStreamId). Same inputs and seed
/// give the same interval. Undefined (NaN) when fewer than 2 finite values remain.
/// The percentile and BCa bootstraps under-cover at small n (measured 92.4 % and 92.5 %
/// at n = 20, normal data, nominal 95 %; the t interval gives 95.3 %); prefer the t
/// interval of `Summarize` for means, and the bootstrap for skewed data at large n.
/// Throws std::invalid_argument if level is not in (0, 1) or resamples < 2.
Interval BootstrapMeanCI(const std::vector<double>& values, double level, int resamples,
                         std::uint64_t seed, BootstrapMethod method = BootstrapMethod::kBca);

/// Stream id under the caller's seed used by the bootstrap resampling.
inline constexpr std::uint64_t kBootstrapStreamId = 0x626f6f7473747261ULL;  // "bootstra"

/// Wilson score interval of a proportion (e.g. the failure rate: successes = failed
/// episodes) at confidence `level`:
///   centre = (k + z^2/2) / (n + z^2), half = z / (n + z^2) sqrt(k (n - k) / n + z^2 / 4),
/// z = Phi^-1((1 + level)/2); exactly 0 at k = 0 and 1 at k = n. n = 0 gives [0, 1].
/// Throws std::invalid_argument if n < 0, k < 0, k > n or level is not in (0, 1).
Interval WilsonInterval(std::int64_t successes, std::int64_t n, double level = 0.95);

/// Result of a two-sided Wilcoxon signed-rank test.
struct WilcoxonResult {
  std::int64_t n{0};      // non-zero differences ranked
  std::int64_t zeros{0};  // zero differences, dropped before ranking (Wilcoxon's method)
  bool ties{false};       // some |differences| are equal (mid-ranks used)
  bool exact{false};      // p from the exact null distribution
  double w_plus{std::numeric_limits<double>::quiet_NaN()};   // sum of ranks of d > 0
  double w_minus{std::numeric_limits<double>::quiet_NaN()};  // sum of ranks of d < 0
  double z{std::numeric_limits<double>::quiet_NaN()};        // normal score (if !exact)
  double p_value{std::numeric_limits<double>::quiet_NaN()};  // two-sided; NaN if n = 0
};

/// Wilcoxon signed-rank test of H0 "the differences are symmetric about 0".
/// Non-finite differences are an error of the caller (use Compare, which drops
/// non-finite pairs). Zeros are dropped before ranking (Wilcoxon's original method, as
/// scipy's zero_method="wilcox"); equal |d| (exact equality) get their mid-rank.
/// p-value: exact when n <= 50 and there are no ties (and no zeros were dropped):
/// p = min(1, 2 min(P(W+ <= w), P(W+ >= w))) from the distribution of W+ counted by
/// dynamic programming over rank sums; otherwise the normal approximation with
/// E W+ = n(n+1)/4, Var W+ = n(n+1)(2n+1)/24 - sum(t^3 - t)/48 over tie groups, and
/// continuity correction z = max(0, |W+ - E| - 1/2) / sd, p = erfc(z / sqrt 2).
/// Throws std::invalid_argument if a difference is not finite.
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences);

/// Exact two-sided p-value of the signed-rank statistic w_plus (an integer) for n
/// untied, non-zero differences, n in [1, 62]. Throws std::invalid_argument otherwise.
double WilcoxonExactPValue(int n, double w_plus);

/// Normal-approximation two-sided p-value (formula of WilcoxonSignedRank) for n ranked
/// differences whose tie groups have sizes `tie_sizes` (groups of 1 may be omitted).
double WilcoxonNormalPValue(std::int64_t n, double w_plus,
                            const std::vector<std::int64_t>& tie_sizes = {});

/// Options of a paired comparison.
struct CompareOptions {
  double level{0.95};     // confidence level of both intervals
  int resamples{2000};    // bootstrap resamples for the relative improvement
  std::uint64_t seed{0};  // bootstrap seed
  BootstrapMethod method{BootstrapMethod::kBca};
};

/// Paired comparison of a baseline `a` and a candidate `b` flown on the same episodes
/// (pair i = episode i, same wind and parameters). Metrics are errors: lower is better.
struct PairedComparison {
  std::int64_t pairs{0};     // pairs used (both values finite)
  std::int64_t dropped{0};   // pairs with a NaN or +-inf value, excluded
  std::int64_t improved{0};  // b_i < a_i
  std::int64_t worsened{0};  // b_i > a_i
  std::int64_t tied{0};      // b_i == a_i
  double mean_a{std::numeric_limits<double>::quiet_NaN()};
  double mean_b{std::numeric_limits<double>::quiet_NaN()};
  /// mean(a_i - b_i); positive when b is better.
  double mean_difference{std::numeric_limits<double>::quiet_NaN()};
  Interval difference_ci;  // paired Student-t interval of mean(a - b)
  /// Paired t test of mean(a - b) = 0, two-sided; NaN if pairs < 2; 1 if every
  /// difference is 0, and 0 if every difference is the same non-zero value.
  double t_p_value{std::numeric_limits<double>::quiet_NaN()};
  /// (mean(a) - mean(b)) / mean(a), i.e. 1 - mean(b)/mean(a): the fraction by which b
  /// lowers the mean error of a (0.2 = 20 % lower). A ratio of means, not a mean of
  /// per-episode ratios (which small a_i would dominate). NaN if mean(a) = 0.
  double relative_improvement{std::numeric_limits<double>::quiet_NaN()};
  /// Paired bootstrap interval of relative_improvement (CompareOptions.method): pairs
  /// are resampled together, so the correlation between a and b is kept.
  Interval relative_ci;
  WilcoxonResult wilcoxon;  // signed-rank test on d_i = a_i - b_i
};

/// Compares `a` (baseline) and `b` (candidate) pair by pair; pairs where either value is
/// NaN or +-inf are dropped (and counted). For a metric where higher is better, swap a
/// and b. The bootstrap resamples pair indices, so pass the pairs in a fixed order
/// (episode index) for reproducible bytes. Throws std::invalid_argument if the sizes
/// differ or the options are out of range.
PairedComparison Compare(const std::vector<double>& a, const std::vector<double>& b,
                         const CompareOptions& options = {});

/// Streaming count, mean, variance, min and max in O(1) memory: Welford's update per
/// value and Chan, Golub & LeVeque's pairwise formula to merge accumulators of shards.
/// NaN and +-inf are counted and excluded (as in Summarize). The result of a merge
/// agrees with a single pass to rounding (~1e-15 relative), but is bit-identical only
/// for the same split and merge order: merge shards in a fixed order.
class StreamingMoments {
 public:
  /// Adds one value.
  void Add(double x);
  /// Adds the values of another accumulator (as if they had been added here).
  void Merge(const StreamingMoments& other);

  [[nodiscard]] std::int64_t count() const { return n_; }
  [[nodiscard]] std::int64_t nan_count() const { return nan_count_; }
  [[nodiscard]] std::int64_t inf_count() const { return inf_count_; }
  /// Mean; NaN when empty.
  [[nodiscard]] double mean() const;
  /// Sample variance (divides by n - 1); NaN when n < 2.
  [[nodiscard]] double variance() const;
  /// Sample standard deviation; NaN when n < 2.
  [[nodiscard]] double stddev() const;
  /// Smallest / largest value; NaN when empty.
  [[nodiscard]] double min() const;
  [[nodiscard]] double max() const;
  /// Student-t interval of the mean (as Summarize). Throws std::invalid_argument if
  /// level is not in (0, 1).
  [[nodiscard]] Interval MeanCI(double level = 0.95) const;

 private:
  std::int64_t n_{0};
  std::int64_t nan_count_{0};
  std::int64_t inf_count_{0};
  double mean_{0.0};
  double m2_{0.0};  // sum of squared deviations from the mean
  double min_{std::numeric_limits<double>::infinity()};
  double max_{-std::numeric_limits<double>::infinity()};
};

/// `x` rounded to `significant` digits (1..17): fixed notation when the decimal exponent
/// e of the rounded value is in [-4, 6) ("0.00123", "12.3", "123000"), scientific
/// otherwise ("1.23e+06"). Non-finite values print as "nan", "inf", "-inf"; a value that
/// rounds to zero never prints a minus sign. Throws std::invalid_argument if
/// `significant` is out of range.
std::string FormatSignificant(double x, int significant);

/// "mean [lo, hi]" for tables, e.g. FormatMeanCI(12.34, {11.81, 12.93}, 3) gives
/// "12.3 [11.8, 12.9]": the mean has `significant` digits and the interval ends are
/// printed with the same number of decimals, so columns align (in scientific range each
/// number gets `significant` digits). When the mean is 0 the interval ends set the
/// scale. Undefined ends print "nan". Throws std::invalid_argument if `significant` is
/// out of range.
std::string FormatMeanCI(double mean, Interval ci, int significant);

}  // namespace deltabench::bench
