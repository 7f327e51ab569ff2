#include "bench/montecarlo/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/random_stream.h"

namespace deltabench::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.14159265358979323846;

void CheckLevel(double level) {
  if (!(level > 0.0 && level < 1.0)) {
    throw std::invalid_argument("confidence level must be in (0, 1), got " + std::to_string(level));
  }
}

// compensated (Neumaier) summation
class Sum {
 public:
  void Add(double x) {
    const double t = s_ + x;
    if (std::fabs(s_) >= std::fabs(x)) {
      c_ += (s_ - t) + x;
    } else {
      c_ += (x - t) + s_;
    }
    s_ = t;
  }
  [[nodiscard]] double value() const { return s_ + c_; }

 private:
  double s_{0.0};
  double c_{0.0};
};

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

// Stirling series of ln Gamma(z) minus its leading terms, for z >= 20 (first omitted
// term < 2e-17)
double StirlingTail(double z) {
  const double r = 1.0 / z;
  const double r2 = r * r;
  return r * (1.0 / 12.0 +
              r2 * (-1.0 / 360.0 + r2 * (1.0 / 1260.0 + r2 * (-1.0 / 1680.0 + r2 / 1188.0))));
}

// ln B(a, b) = ln Gamma(a) + ln Gamma(b) - ln Gamma(a + b); for a large argument the
// difference ln Gamma(a) - ln Gamma(a + b) is formed from the Stirling series so that
// it does not lose digits to the cancellation of two large lgamma values
double LogBeta(double a, double b) {
  if (a < b) std::swap(a, b);
  if (a < 20.0) return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
  const double diff = -b * std::log(a) - (a + b - 0.5) * std::log1p(b / a) + b + StirlingTail(a) -
                      StirlingTail(a + b);
  return std::lgamma(b) + diff;
}

// I_x(a, b) given x, y = 1 - x and their logarithms (so that callers can pass them
// without cancellation).
//
// The continued fraction I = front / (1 + d1/(1 + d2/(1 + ...))) (DLMF 8.17.22) is
// evaluated in its even-contracted form, I = front (1 + W) / (e1 + W) with
// W = d2 - d2 d3/(e3 + d4 - d4 d5/(e5 + d6 - ...)), where e_m = 1 + d_m for odd m is
// computed as y + [a(2k+1-b) + k(3k+2-b)] x / ((a+2k)(a+2k+1)), m = 2k+1. For b <= 1
// every term of e_m is non-negative, so nothing cancels even when a is huge (the plain
// fraction loses about log10(a) digits near x = a/(a+b), e.g. the Student-t tail at
// large df). The side (a, b, x) or (b, a, y) is chosen so that the fraction converges
// fast and, where one of a, b is <= 1, so that the stable side is used.
double IncompleteBeta(double a, double b, double x, double y, double log_x, double log_y) {
  if (x <= 0.0) return 0.0;
  if (y <= 0.0) return 1.0;
  bool flip = x > (a + 1.0) / (a + b + 2.0);
  if (b <= 1.0 && x <= a / (a + b)) flip = false;
  if (a <= 1.0 && x >= a / (a + b)) flip = true;
  if (flip) {
    std::swap(a, b);
    std::swap(x, y);
    std::swap(log_x, log_y);
  }
  const double front = std::exp(a * log_x + b * log_y - LogBeta(a, b)) / a;
  // d_m for even m = 2k and e_m = 1 + d_m for odd m = 2k + 1
  const auto d_even = [&](double k) {
    return k * (b - k) * x / ((a + 2.0 * k - 1.0) * (a + 2.0 * k));
  };
  const auto d_odd = [&](double k) {
    return -(a + k) * (a + b + k) * x / ((a + 2.0 * k) * (a + 2.0 * k + 1.0));
  };
  const auto e_odd = [&](double k) {
    return y + (a * (2.0 * k + 1.0 - b) + k * (3.0 * k + 2.0 - b)) * x /
                   ((a + 2.0 * k) * (a + 2.0 * k + 1.0));
  };
  // modified Lentz evaluation of W
  constexpr double kTiny = 1e-300;
  double w = d_even(1.0);
  if (std::fabs(w) < kTiny) w = kTiny;
  double c = w;
  double dd = 0.0;
  const int max_terms = 1000 + static_cast<int>(10.0 * std::sqrt(a + b));
  for (int k = 2; k <= max_terms; ++k) {
    const double kk = static_cast<double>(k);
    const double alpha = -d_even(kk - 1.0) * d_odd(kk - 1.0);
    const double beta = e_odd(kk - 1.0) + d_even(kk);
    dd = beta + alpha * dd;
    if (std::fabs(dd) < kTiny) dd = kTiny;
    c = beta + alpha / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    dd = 1.0 / dd;
    const double delta = c * dd;
    w *= delta;
    if (std::fabs(delta - 1.0) < 0.5 * kEps) break;
  }
  const double value = front * (1.0 + w) / (e_odd(0.0) + w);
  return flip ? 1.0 - value : value;
}

// ln of the Student-t density constant Gamma((v+1)/2) / (sqrt(v pi) Gamma(v/2))
double LogTDensityConstant(double df) { return -LogBeta(0.5 * df, 0.5) - 0.5 * std::log(df); }

// ln of the power-law bound c v^((v-1)/2) t^-v of P(T > t) (the density is below
// c (t^2/v)^(-(v+1)/2)); it is also the asymptotic tail for t^2 >> v
double LogTTailBound(double log_t, double df) {
  return LogTDensityConstant(df) + 0.5 * (df - 1.0) * std::log(df) - df * log_t;
}

// P(T > t) for t >= 0, computed from the tail (no cancellation)
double TUpperTail(double t, double df) {
  if (t == 0.0) return 0.5;
  if (std::isinf(t)) return 0.0;
  const double r = t / std::sqrt(df);
  // relative error of the asymptotic tail is of order v^2 / t^2 < 1e-190
  if (r > 1e100) return std::exp(LogTTailBound(std::log(t), df));
  const double s = r * r;  // t^2 / v
  const double x = 1.0 / (1.0 + s);
  const double y = s / (1.0 + s);
  const double log_x = -std::log1p(s);
  const double log_y = std::log(s) - std::log1p(s);
  return 0.5 * IncompleteBeta(0.5 * df, 0.5, x, y, log_x, log_y);
}

// ln P(T > t) for t > 0, without underflow in the far tail
double LogTUpperTail(double t, double df) {
  if (t / std::sqrt(df) > 1e100) return LogTTailBound(std::log(t), df);
  return std::log(TUpperTail(t, df));
}

// ln of the Student-t density at t > 0, without overflow of t^2
double LogTDensity(double t, double df) {
  const double r = t / std::sqrt(df);
  const double log1p_s = r < 1e100 ? std::log1p(r * r) : 2.0 * std::log(r);
  return LogTDensityConstant(df) - 0.5 * (df + 1.0) * log1p_s;
}

// t > 0 with P(T > t) = q, for q in (0, 0.5); +inf when that t exceeds the double range
double TUpperQuantile(double q, double df) {
  if (df == 1.0) return 1.0 / std::tan(kPi * q);
  if (df == 2.0) return (1.0 - 2.0 * q) / std::sqrt(2.0 * q * (1.0 - q));
  const double z = -NormalQuantile(q);
  // Cornish-Fisher expansion (Abramowitz & Stegun 26.7.5)
  const double z2 = z * z;
  const double g1 = (z2 + 1.0) * z / 4.0;
  const double g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
  const double g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
  const double g4 =
      ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
  const double cf = z + (g1 + (g2 + (g3 + g4 / df) / df) / df) / df;
  if (df >= 1e8) return cf;

  // bracket [lo, hi]: S(1e-300) rounds to 1/2 > q; the tail bound equals q at a t above
  // the root
  const double log_q = std::log(q);
  const double log_max = std::log(std::numeric_limits<double>::max());
  double lo = 1e-300;
  const double log_hi = (LogTDensityConstant(df) + 0.5 * (df - 1.0) * std::log(df) - log_q) / df;
  double hi;
  if (log_hi < log_max) {
    hi = std::exp(log_hi);
  } else {
    hi = std::numeric_limits<double>::max();
    if (LogTUpperTail(hi, df) > log_q) return kInf;
  }
  double t = (cf > lo && cf < hi) ? cf : std::exp(0.5 * (std::log(lo) + std::log(hi)));
  for (int it = 0; it < 500; ++it) {
    const double ls = LogTUpperTail(t, df);
    if (ls > log_q) {
      lo = t;
    } else if (ls < log_q) {
      hi = t;
    } else {
      return t;
    }
    // newton step in u = ln t on g(u) = ln S - ln q, dg/du = -t f(t) / S(t); the update
    // is multiplicative so that t keeps full precision
    const double du = (ls - log_q) * std::exp(ls - LogTDensity(t, df) - std::log(t));
    double next = t * std::exp(du);
    if (!(next > lo && next < hi)) {
      next = std::exp(0.5 * (std::log(lo) + std::log(hi)));  // bisect in ln t
    }
    if (std::fabs(next - t) <= 2.0 * kEps * t || hi - lo <= 2.0 * kEps * hi) return next;
    t = next;
  }
  return t;
}

// uniform index in [0, n) without modulo bias
std::size_t UniformIndex(RandomStream& rng, std::size_t n) {
  const std::uint64_t n64 = n;
  const std::uint64_t threshold = (0 - n64) % n64;  // 2^64 mod n
  std::uint64_t r = rng.NextU64();
  while (r < threshold) r = rng.NextU64();
  return static_cast<std::size_t>(r % n64);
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

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  if (std::isnan(p)) return kNaN;
  if (p < 0.0 || p > 1.0) {
    throw std::invalid_argument("normal quantile needs p in [0, 1], got " + std::to_string(p));
  }
  if (p == 0.0) return -kInf;
  if (p == 1.0) return kInf;
  if (p == 0.5) return 0.0;
  // work in the lower half, where p is exact; 1 - p is exact for p >= 0.5
  if (p > 0.5) return -NormalQuantile(1.0 - p);

  // Acklam's rational approximation
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // halley refinement on Phi(x) - p (x < 0 here, so Phi comes from the small tail)
  for (int it = 0; it < 3; ++it) {
    const double e = NormalCdf(x) - p;
    const double u = e * std::sqrt(2.0 * kPi) * std::exp(0.5 * x * x);
    const double next = x - u / (1.0 + 0.5 * x * u);
    const bool done = std::fabs(next - x) <= 4.0 * kEps * std::fabs(x);
    x = next;
    if (done) break;
  }
  return x;
}

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0)) {
    throw std::invalid_argument("incomplete beta needs a > 0, b > 0, x in [0, 1]");
  }
  const double y = 1.0 - x;
  return IncompleteBeta(a, b, x, y, std::log(x), std::log1p(-x));
}

double StudentTCdf(double t, double df) {
  if (!(df > 0.0)) {
    throw std::invalid_argument("Student t needs df > 0, got " + std::to_string(df));
  }
  if (std::isnan(t)) return kNaN;
  if (t >= 0.0) return 1.0 - TUpperTail(t, df);
  return TUpperTail(-t, df);
}

double StudentTQuantile(double p, double df) {
  if (!(df > 0.0)) {
    throw std::invalid_argument("Student t needs df > 0, got " + std::to_string(df));
  }
  if (std::isnan(p)) return kNaN;
  if (p < 0.0 || p > 1.0) {
    throw std::invalid_argument("Student t quantile needs p in [0, 1], got " + std::to_string(p));
  }
  if (p == 0.0) return -kInf;
  if (p == 1.0) return kInf;
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -TUpperQuantile(p, df);
  return TUpperQuantile(1.0 - p, df);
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
  std::vector<double> xa;
  std::vector<double> xb;
  std::vector<double> diff;
  xa.reserve(a.size());
  xb.reserve(a.size());
  diff.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) {
      ++c.dropped;
      continue;
    }
    xa.push_back(a[i]);
    xb.push_back(b[i]);
    diff.push_back(a[i] - b[i]);
    if (b[i] < a[i]) {
      ++c.improved;
    } else if (b[i] > a[i]) {
      ++c.worsened;
    } else {
      ++c.tied;
    }
  }
  const std::size_t n = xa.size();
  c.pairs = static_cast<std::int64_t>(n);
  if (n == 0) return c;

  Sum sa;
  Sum sb;
  for (std::size_t i = 0; i < n; ++i) {
    sa.Add(xa[i]);
    sb.Add(xb[i]);
  }
  const double nd = static_cast<double>(n);
  const double sum_a = sa.value();
  const double sum_b = sb.value();
  c.mean_a = sum_a / nd;
  c.mean_b = sum_b / nd;

  // paired t on the differences
  const MeanVar mv = MeanAndVariance(diff);
  c.mean_difference = mv.mean;
  c.difference_ci = TInterval(mv.mean, mv.variance, c.pairs, options.level);
  if (n >= 2) {
    const double se = std::sqrt(mv.variance / nd);
    if (se > 0.0) {
      const double t = std::fabs(mv.mean) / se;
      c.t_p_value = std::min(1.0, 2.0 * StudentTCdf(-t, nd - 1.0));
    } else {
      c.t_p_value = mv.mean == 0.0 ? 1.0 : 0.0;
    }
  }

  c.wilcoxon = WilcoxonSignedRank(diff);

  // relative improvement 1 - mean(b)/mean(a) and its paired bootstrap interval
  if (sum_a == 0.0) return c;
  c.relative_improvement = 1.0 - sum_b / sum_a;
  if (n < 2) return c;
  RandomStream rng(options.seed, kBootstrapStreamId);
  std::vector<double> replicates(static_cast<std::size_t>(options.resamples));
  for (double& r : replicates) {
    double ra = 0.0;
    double rb = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = UniformIndex(rng, n);
      ra += xa[k];
      rb += xb[k];
    }
    // a resample whose mean(a) is 0 has no ratio: count it as no improvement
    r = ra != 0.0 ? 1.0 - rb / ra : 0.0;
  }
  std::vector<double> jackknife;
  if (options.method == BootstrapMethod::kBca) {
    jackknife.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double ja = sum_a - xa[i];
      jackknife[i] = ja != 0.0 ? 1.0 - (sum_b - xb[i]) / ja : 0.0;
    }
  }
  c.relative_ci = BootstrapInterval(replicates, c.relative_improvement, jackknife, options.level,
                                    options.method);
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
