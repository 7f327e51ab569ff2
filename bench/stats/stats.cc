#include "bench/stats/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "common/random_stream.h"

namespace deltabench::bench {

void CompensatedSum::Add(double x) {
  const double t = s_ + x;
  if (std::fabs(s_) >= std::fabs(x)) {
    c_ += (s_ - t) + x;
  } else {
    c_ += (x - t) + s_;
  }
  s_ = t;
}

std::size_t UniformIndex(RandomStream& rng, std::size_t n) {
  const std::uint64_t n64 = n;
  const std::uint64_t threshold = (0 - n64) % n64;  // 2^64 mod n
  std::uint64_t r = rng.NextU64();
  while (r < threshold) r = rng.NextU64();
  return static_cast<std::size_t>(r % n64);
}

namespace {

using Sum = CompensatedSum;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void CheckLevel(double level) {
  if (!(level > 0.0 && level < 1.0)) {
    throw std::invalid_argument("confidence level must be in (0, 1), got " + std::to_string(level));
  }
}

// mean and sample variance of finite values (two-pass, compensated, with the
// correction term of the corrected two-pass algorithm)
struct MeanVar {
  double mean{kNaN};
  double variance{kNaN};
};

MeanVar MeanAndVariance(const std::vector<double>& x) {
  MeanVar r;
  const std::size_t n = x.size();
  if (n == 0) return r;
  Sum s;
  for (double v : x) s.Add(v);
  r.mean = s.value() / static_cast<double>(n);
  if (n < 2) return r;
  Sum d;
  Sum d2;
  for (double v : x) {
    const double e = v - r.mean;
    d.Add(e);
    d2.Add(e * e);
  }
  const double corr = d.value() * d.value() / static_cast<double>(n);
  r.variance = std::max(0.0, (d2.value() - corr) / static_cast<double>(n - 1));
  return r;
}

// Student-t interval mean +- t s / sqrt(n)
Interval TInterval(double mean, double variance, std::int64_t n, double level) {
  Interval ci;
  ci.level = level;
  if (n < 2 || !std::isfinite(variance)) return ci;
  const double t = StudentTQuantile(0.5 * (1.0 + level), static_cast<double>(n - 1));
  const double half = t * std::sqrt(variance / static_cast<double>(n));
  ci.lo = mean - half;
  ci.hi = mean + half;
  return ci;
}

// The distributions are Boost.Math's, evaluated in long double (a 64-bit significand on
// x86-64) and rounded once to double. In double, Boost 1.74 rounds intermediate results:
// its normal quantile is off by up to 2 ulp, its t quantile by up to 60 ulp at df = 6.
// The public functions check their arguments themselves, so Boost raises nothing: an
// overflow gives +-inf (the quantiles at p = 0 and 1), a domain error NaN.
namespace policies = boost::math::policies;
using Policy = policies::policy<policies::domain_error<policies::ignore_error>,
                                policies::overflow_error<policies::ignore_error>,
                                policies::evaluation_error<policies::ignore_error>>;
using Wide = long double;
using Normal = boost::math::normal_distribution<Wide, Policy>;
using StudentT = boost::math::students_t_distribution<Wide, Policy>;

// x rounded to double; +-inf beyond the double range, NaN stays NaN
double ToDouble(Wide x) {
  if (std::fabs(x) > static_cast<Wide>(std::numeric_limits<double>::max())) {
    return x > 0 ? kInf : -kInf;
  }
  return static_cast<double>(x);
}

void CheckDf(double df) {
  if (!(df > 0.0)) {
    throw std::invalid_argument("Student t needs df > 0, got " + std::to_string(df));
  }
}

// interval from bootstrap replicates (sorted in place) of a statistic with estimate
// theta and jackknife values (for BCa)
Interval BootstrapInterval(std::vector<double>& replicates, double theta,
                           const std::vector<double>& jackknife, double level,
                           BootstrapMethod method) {
  Interval ci;
  ci.level = level;
  std::sort(replicates.begin(), replicates.end());
  const double alpha = 0.5 * (1.0 - level);
  double q_lo = alpha;
  double q_hi = 1.0 - alpha;
  if (method == BootstrapMethod::kBca) {
    const double b = static_cast<double>(replicates.size());
    const auto below = std::lower_bound(replicates.begin(), replicates.end(), theta);
    const auto above = std::upper_bound(replicates.begin(), replicates.end(), theta);
    double frac = (static_cast<double>(below - replicates.begin()) +
                   0.5 * static_cast<double>(above - below)) /
                  b;
    frac = std::clamp(frac, 0.5 / b, 1.0 - 0.5 / b);
    const double z0 = NormalQuantile(frac);
    // acceleration from the jackknife
    Sum mean_sum;
    for (double v : jackknife) mean_sum.Add(v);
    const double jmean = mean_sum.value() / static_cast<double>(jackknife.size());
    Sum s2;
    Sum s3;
    for (double v : jackknife) {
      const double d = jmean - v;
      s2.Add(d * d);
      s3.Add(d * d * d);
    }
    const double den = 6.0 * std::pow(s2.value(), 1.5);
    const double acc = den > 0.0 ? s3.value() / den : 0.0;
    const auto adjust = [&](double q) {
      const double zq = NormalQuantile(q);
      const double denom = 1.0 - acc * (z0 + zq);
      if (!(denom > 0.0)) return zq < 0.0 ? 0.0 : 1.0;
      return NormalCdf(z0 + (z0 + zq) / denom);
    };
    q_lo = adjust(alpha);
    q_hi = adjust(1.0 - alpha);
  }
  ci.lo = Quantile(replicates, q_lo);
  ci.hi = Quantile(replicates, q_hi);
  return ci;
}

void CheckBootstrap(double level, int resamples) {
  CheckLevel(level);
  if (resamples < 2) {
    throw std::invalid_argument("bootstrap needs at least 2 resamples, got " +
                                std::to_string(resamples));
  }
}

// continuity-corrected normal score of the signed-rank statistic, tie-corrected variance;
// NaN when the variance is zero (n = 0)
double SignedRankScore(std::int64_t n, double w_plus, const std::vector<std::int64_t>& tie_sizes) {
  const double nd = static_cast<double>(n);
  const double mean = nd * (nd + 1.0) / 4.0;
  double tie_term = 0.0;
  for (std::int64_t t : tie_sizes) {
    const double td = static_cast<double>(t);
    tie_term += td * td * td - td;
  }
  const double var = nd * (nd + 1.0) * (2.0 * nd + 1.0) / 24.0 - tie_term / 48.0;
  if (!(var > 0.0)) return kNaN;
  const double dev = std::max(0.0, std::fabs(w_plus - mean) - 0.5);
  return (w_plus >= mean ? dev : -dev) / std::sqrt(var);
}

// 2^n as a double (exact)
double PowerOfTwo(int n) { return std::ldexp(1.0, n); }

}  // namespace

double NormalCdf(double x) { return ToDouble(boost::math::cdf(Normal(), Wide{x})); }

double NormalQuantile(double p) {
  if (std::isnan(p)) return kNaN;
  if (p < 0.0 || p > 1.0) {
    throw std::invalid_argument("normal quantile needs p in [0, 1], got " + std::to_string(p));
  }
  return ToDouble(boost::math::quantile(Normal(), Wide{p}));
}

double StudentTCdf(double t, double df) {
  CheckDf(df);
  if (std::isnan(t)) return kNaN;
  return ToDouble(boost::math::cdf(StudentT(df), Wide{t}));
}

double StudentTQuantile(double p, double df) {
  CheckDf(df);
  if (std::isnan(p)) return kNaN;
  if (p < 0.0 || p > 1.0) {
    throw std::invalid_argument("Student t quantile needs p in [0, 1], got " + std::to_string(p));
  }
  // the normal limit: Boost's long double quantile has no branch for infinite df
  if (std::isinf(df)) return NormalQuantile(p);
  return ToDouble(boost::math::quantile(StudentT(df), Wide{p}));
}

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) throw std::invalid_argument("quantile of an empty set");
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument("quantile needs q in [0, 1], got " + std::to_string(q));
  }
  const std::size_t n = sorted.size();
  const double h = static_cast<double>(n - 1) * q;
  const double fl = std::floor(h);
  const auto j = static_cast<std::size_t>(fl);
  if (j + 1 >= n) return sorted[n - 1];
  const double g = h - fl;
  const double x0 = sorted[j];
  const double x1 = sorted[j + 1];
  // interpolate from the nearer end (exact at g = 0 and g = 1)
  return g < 0.5 ? x0 + g * (x1 - x0) : x1 - (1.0 - g) * (x1 - x0);
}

Summary Summarize(std::vector<double> values, double level) {
  CheckLevel(level);
  Summary s;
  s.mean_ci.level = level;
  std::size_t kept = 0;
  for (double v : values) {
    if (std::isnan(v)) {
      ++s.nan_count;
    } else if (std::isinf(v)) {
      ++s.inf_count;
    } else {
      values[kept++] = (v == 0.0) ? 0.0 : v;  // -0.0 -> +0.0
    }
  }
  values.resize(kept);
  s.count = static_cast<std::int64_t>(kept);
  if (kept == 0) return s;
  std::sort(values.begin(), values.end());
  const MeanVar mv = MeanAndVariance(values);
  s.mean = mv.mean;
  s.stddev = std::sqrt(mv.variance);
  s.min = values.front();
  s.max = values.back();
  s.p5 = Quantile(values, 0.05);
  s.p50 = Quantile(values, 0.50);
  s.p95 = Quantile(values, 0.95);
  s.mean_ci = TInterval(mv.mean, mv.variance, s.count, level);
  return s;
}

Interval BootstrapMeanCI(const std::vector<double>& values, double level, int resamples,
                         std::uint64_t seed, BootstrapMethod method) {
  CheckBootstrap(level, resamples);
  std::vector<double> x;
  x.reserve(values.size());
  for (double v : values) {
    if (std::isfinite(v)) x.push_back(v);
  }
  Interval ci;
  ci.level = level;
  const std::size_t n = x.size();
  if (n < 2) return ci;
  Sum total;
  for (double v : x) total.Add(v);
  const double sum = total.value();
  const double nd = static_cast<double>(n);
  const double theta = sum / nd;

  RandomStream rng(seed, kBootstrapStreamId);
  std::vector<double> replicates(static_cast<std::size_t>(resamples));
  for (double& r : replicates) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += x[UniformIndex(rng, n)];
    r = s / nd;
  }
  std::vector<double> jackknife;
  if (method == BootstrapMethod::kBca) {
    jackknife.resize(n);
    for (std::size_t i = 0; i < n; ++i) jackknife[i] = (sum - x[i]) / (nd - 1.0);
  }
  return BootstrapInterval(replicates, theta, jackknife, level, method);
}

Interval WilsonInterval(std::int64_t successes, std::int64_t n, double level) {
  CheckLevel(level);
  if (n < 0 || successes < 0 || successes > n) {
    throw std::invalid_argument("Wilson interval needs 0 <= successes <= n, got " +
                                std::to_string(successes) + " of " + std::to_string(n));
  }
  Interval ci;
  ci.level = level;
  const double z = NormalQuantile(0.5 * (1.0 + level));
  const double z2 = z * z;
  const double k = static_cast<double>(successes);
  const double nd = static_cast<double>(n);
  const double centre = (k + 0.5 * z2) / (nd + z2);
  const double spread = n > 0 ? k * (nd - k) / nd : 0.0;
  const double half = z / (nd + z2) * std::sqrt(spread + 0.25 * z2);
  ci.lo = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  ci.hi = successes == n ? 1.0 : std::min(1.0, centre + half);
  return ci;
}

double WilcoxonExactPValue(int n, double w_plus) {
  if (n < 1 || n > 62) {
    throw std::invalid_argument("exact signed-rank distribution needs 1 <= n <= 62");
  }
  const int total = n * (n + 1) / 2;
  if (!(w_plus >= 0.0 && w_plus <= total) || w_plus != std::floor(w_plus)) {
    throw std::invalid_argument("signed-rank statistic must be an integer in [0, n(n+1)/2]");
  }
  // counts[s] = number of subsets of {1..n} whose ranks sum to s
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(total) + 1, 0);
  counts[0] = 1;
  int reach = 0;
  for (int r = 1; r <= n; ++r) {
    reach += r;
    for (int s = reach; s >= r; --s) {
      counts[static_cast<std::size_t>(s)] += counts[static_cast<std::size_t>(s - r)];
    }
  }
  const int w = static_cast<int>(w_plus);
  // P(W <= w) and P(W >= w) = P(W <= total - w) by symmetry
  const int lower = std::min(w, total - w);
  std::uint64_t cum = 0;
  for (int s = 0; s <= lower; ++s) cum += counts[static_cast<std::size_t>(s)];
  const double tail = static_cast<double>(cum) / PowerOfTwo(n);
  return std::min(1.0, 2.0 * tail);
}

double WilcoxonNormalPValue(std::int64_t n, double w_plus,
                            const std::vector<std::int64_t>& tie_sizes) {
  const double z = SignedRankScore(n, w_plus, tie_sizes);
  return std::isnan(z) ? kNaN : std::erfc(std::fabs(z) / std::sqrt(2.0));
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences) {
  WilcoxonResult r;
  std::vector<double> d;
  d.reserve(differences.size());
  for (double v : differences) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument("Wilcoxon signed-rank test needs finite differences");
    }
    if (v == 0.0) {
      ++r.zeros;
    } else {
      d.push_back(v);
    }
  }
  const std::size_t n = d.size();
  r.n = static_cast<std::int64_t>(n);
  if (n == 0) return r;
  // rank |d| with mid-ranks for ties
  std::sort(d.begin(), d.end(), [](double u, double v) { return std::fabs(u) < std::fabs(v); });
  std::vector<std::int64_t> tie_sizes;
  Sum w_plus;
  Sum w_minus;
  std::size_t i = 0;
  while (i < n) {
    std::size_t j = i + 1;
    while (j < n && std::fabs(d[j]) == std::fabs(d[i])) ++j;
    // ranks i+1 .. j share their mean
    const double rank = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));
    if (j - i > 1) tie_sizes.push_back(static_cast<std::int64_t>(j - i));
    for (std::size_t k = i; k < j; ++k) (d[k] > 0.0 ? w_plus : w_minus).Add(rank);
    i = j;
  }
  r.w_plus = w_plus.value();
  r.w_minus = w_minus.value();
  r.ties = !tie_sizes.empty();
  if (n <= 50 && !r.ties && r.zeros == 0) {
    r.exact = true;
    r.p_value = WilcoxonExactPValue(static_cast<int>(n), r.w_plus);
    return r;
  }
  r.z = SignedRankScore(r.n, r.w_plus, tie_sizes);
  r.p_value = WilcoxonNormalPValue(r.n, r.w_plus, tie_sizes);
  return r;
}

namespace {

// The pairs where both values are finite, and their differences a - b.
struct FinitePairs {
  std::vector<double> a;
  std::vector<double> b;
  std::vector<double> diff;
};

// The finite pairs of a and b; counts in `c` the pairs dropped, improved, worsened, tied.
FinitePairs CollectPairs(const std::vector<double>& a, const std::vector<double>& b,
                         PairedComparison* c) {
  FinitePairs p;
  p.a.reserve(a.size());
  p.b.reserve(a.size());
  p.diff.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) {
      ++c->dropped;
      continue;
    }
    p.a.push_back(a[i]);
    p.b.push_back(b[i]);
    p.diff.push_back(a[i] - b[i]);
    if (b[i] < a[i]) {
      ++c->improved;
    } else if (b[i] > a[i]) {
      ++c->worsened;
    } else {
      ++c->tied;
    }
  }
  return p;
}

// The paired t on the differences: their mean, its interval and the two-sided p.
void PairedT(const std::vector<double>& diff, double level, PairedComparison* c) {
  const double nd = static_cast<double>(diff.size());
  const MeanVar mv = MeanAndVariance(diff);
  c->mean_difference = mv.mean;
  c->difference_ci = TInterval(mv.mean, mv.variance, c->pairs, level);
  if (diff.size() >= 2) {
    const double se = std::sqrt(mv.variance / nd);
    if (se > 0.0) {
      const double t = std::fabs(mv.mean) / se;
      c->t_p_value = std::min(1.0, 2.0 * StudentTCdf(-t, nd - 1.0));
    } else {
      c->t_p_value = mv.mean == 0.0 ? 1.0 : 0.0;
    }
  }
}

// The paired bootstrap interval of the relative improvement 1 - sum_b/sum_a.
Interval RelativeImprovementInterval(const FinitePairs& p, double sum_a, double sum_b,
                                     double estimate, const CompareOptions& options) {
  const std::size_t n = p.a.size();
  RandomStream rng(options.seed, kBootstrapStreamId);
  std::vector<double> replicates(static_cast<std::size_t>(options.resamples));
  for (double& r : replicates) {
    double ra = 0.0;
    double rb = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = UniformIndex(rng, n);
      ra += p.a[k];
      rb += p.b[k];
    }
    // a resample whose mean(a) is 0 has no ratio: count it as no improvement
    r = ra != 0.0 ? 1.0 - rb / ra : 0.0;
  }
  std::vector<double> jackknife;
  if (options.method == BootstrapMethod::kBca) {
    jackknife.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double ja = sum_a - p.a[i];
      jackknife[i] = ja != 0.0 ? 1.0 - (sum_b - p.b[i]) / ja : 0.0;
    }
  }
  return BootstrapInterval(replicates, estimate, jackknife, options.level, options.method);
}

}  // namespace

PairedComparison Compare(const std::vector<double>& a, const std::vector<double>& b,
                         const CompareOptions& options) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("paired comparison needs equal sizes, got " +
                                std::to_string(a.size()) + " and " + std::to_string(b.size()));
  }
  CheckBootstrap(options.level, options.resamples);
  PairedComparison c;
  c.difference_ci.level = options.level;
  c.relative_ci.level = options.level;
  const FinitePairs pairs = CollectPairs(a, b, &c);
  const std::size_t n = pairs.a.size();
  c.pairs = static_cast<std::int64_t>(n);
  if (n == 0) return c;

  Sum sa;
  Sum sb;
  for (std::size_t i = 0; i < n; ++i) {
    sa.Add(pairs.a[i]);
    sb.Add(pairs.b[i]);
  }
  const double nd = static_cast<double>(n);
  const double sum_a = sa.value();
  const double sum_b = sb.value();
  c.mean_a = sum_a / nd;
  c.mean_b = sum_b / nd;
  PairedT(pairs.diff, options.level, &c);
  c.wilcoxon = WilcoxonSignedRank(pairs.diff);

  // relative improvement 1 - mean(b)/mean(a) and its paired bootstrap interval
  if (sum_a == 0.0) return c;
  c.relative_improvement = 1.0 - sum_b / sum_a;
  if (n < 2) return c;
  c.relative_ci = RelativeImprovementInterval(pairs, sum_a, sum_b, c.relative_improvement, options);
  return c;
}

void StreamingMoments::Add(double x) {
  if (std::isnan(x)) {
    ++nan_count_;
    return;
  }
  if (std::isinf(x)) {
    ++inf_count_;
    return;
  }
  ++n_;
  const double delta = x - mean_;
  mean_ += delta / static_cast<double>(n_);
  m2_ += delta * (x - mean_);
  min_ = std::min(min_, x);
  max_ = std::max(max_, x);
}

void StreamingMoments::Merge(const StreamingMoments& other) {
  nan_count_ += other.nan_count_;
  inf_count_ += other.inf_count_;
  if (other.n_ == 0) return;
  if (n_ == 0) {
    n_ = other.n_;
    mean_ = other.mean_;
    m2_ = other.m2_;
    min_ = other.min_;
    max_ = other.max_;
    return;
  }
  const double na = static_cast<double>(n_);
  const double nb = static_cast<double>(other.n_);
  const double n = na + nb;
  const double delta = other.mean_ - mean_;
  mean_ += delta * (nb / n);
  m2_ += other.m2_ + delta * delta * (na * nb / n);
  n_ += other.n_;
  min_ = std::min(min_, other.min_);
  max_ = std::max(max_, other.max_);
}

double StreamingMoments::mean() const { return n_ > 0 ? mean_ : kNaN; }

double StreamingMoments::variance() const {
  return n_ > 1 ? std::max(0.0, m2_) / static_cast<double>(n_ - 1) : kNaN;
}

double StreamingMoments::stddev() const { return std::sqrt(variance()); }

double StreamingMoments::min() const { return n_ > 0 ? min_ : kNaN; }

double StreamingMoments::max() const { return n_ > 0 ? max_ : kNaN; }

Interval StreamingMoments::MeanCI(double level) const {
  CheckLevel(level);
  return TInterval(mean(), variance(), n_, level);
}

namespace {

void CheckSignificant(int significant) {
  if (significant < 1 || significant > 17) {
    throw std::invalid_argument("significant digits must be in [1, 17], got " +
                                std::to_string(significant));
  }
}

std::string NonFinite(double x) {
  if (std::isnan(x)) return "nan";
  return x > 0.0 ? "inf" : "-inf";
}

// decimal exponent of x after rounding to `significant` digits
int RoundedExponent(double x, int significant) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*e", significant - 1, x);
  const char* e = std::strchr(buf, 'e');
  return e != nullptr ? std::atoi(e + 1) : 0;
}

// drops the sign of a printed number that is all zeros ("-0.00" -> "0.00")
std::string NoNegativeZero(std::string s) {
  if (!s.empty() && s[0] == '-' && s.find_first_not_of("0.", 1) == std::string::npos) {
    s.erase(0, 1);
  }
  return s;
}

bool FixedRange(int exponent) { return exponent >= -4 && exponent < 6; }

std::string Fixed(double x, int decimals) {
  if (!std::isfinite(x)) return NonFinite(x);
  char buf[400];
  if (decimals >= 0) {
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, x);
  } else {
    // round to 10^-decimals, then print the integer
    const double unit = std::pow(10.0, -decimals);
    std::snprintf(buf, sizeof(buf), "%.0f", std::round(x / unit) * unit);
  }
  return NoNegativeZero(buf);
}

std::string Scientific(double x, int significant) {
  if (!std::isfinite(x)) return NonFinite(x);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*e", significant - 1, x);
  std::string s(buf);
  // "-0.00e+00" -> "0.00e+00"
  const std::size_t e = s.find('e');
  if (!s.empty() && s[0] == '-' && s.find_first_not_of("0.", 1) == e) s.erase(0, 1);
  return s;
}

}  // namespace

std::string FormatSignificant(double x, int significant) {
  CheckSignificant(significant);
  if (!std::isfinite(x)) return NonFinite(x);
  if (x == 0.0) return Fixed(0.0, significant - 1);
  const int e = RoundedExponent(x, significant);
  if (FixedRange(e)) return Fixed(x, significant - 1 - e);
  return Scientific(x, significant);
}

std::string FormatMeanCI(double mean, Interval ci, int significant) {
  CheckSignificant(significant);
  double ref = mean;
  if (!std::isfinite(ref) || ref == 0.0) {
    ref = 0.0;
    if (std::isfinite(ci.lo)) ref = std::max(ref, std::fabs(ci.lo));
    if (std::isfinite(ci.hi)) ref = std::max(ref, std::fabs(ci.hi));
  }
  if (ref == 0.0) {
    return Fixed(mean, significant - 1) + " [" + Fixed(ci.lo, significant - 1) + ", " +
           Fixed(ci.hi, significant - 1) + "]";
  }
  const int e = RoundedExponent(ref, significant);
  if (FixedRange(e)) {
    const int decimals = significant - 1 - e;
    return Fixed(mean, decimals) + " [" + Fixed(ci.lo, decimals) + ", " + Fixed(ci.hi, decimals) +
           "]";
  }
  return Scientific(mean, significant) + " [" + Scientific(ci.lo, significant) + ", " +
         Scientific(ci.hi, significant) + "]";
}

}  // namespace deltabench::bench
