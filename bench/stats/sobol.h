#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

/// Global (variance-based) sensitivity of an episode metric f to D randomised factors:
/// first-order indices S_j (the share of Var f explained by factor j alone) and
/// total-effect indices ST_j (the share that involves factor j at all, interactions
/// included), from a Saltelli design on the unit cube, with bootstrap intervals.
///
/// The design. Two n x d matrices A and B hold the first and the last d coordinates of n
/// points of a 2d-dimensional Sobol sequence. From them the evaluated design has D + 2
/// rows per sample i in [0, n), in this order (row = i (D + 2) + r):
///   r = 0      A_i
///   r = 1      B_i
///   r = 2 + j  AB^(j)_i, i.e. A_i with its column j taken from B_i  (j in [0, D))
/// so the whole analysis costs n (D + 2) evaluations of f (episodes). D is normally d;
/// a caller may add factors of its own that are not columns of A and B (the estimator
/// takes D from its arguments, never from the points).
///
/// The estimators (Saltelli et al. 2010, "Variance based sensitivity analysis of model
/// output", Table 2), over the m samples whose D + 2 values are all finite:
///   V    = sample variance (divisor 2m - 1) of the 2m values f(A_i), f(B_i)
///   V_j  = 1/m sum_i (f(B_i) - mean) (f(AB^(j)_i) - f(A_i))  (Saltelli 2010; f(B)
///          centred on the mean of the A and B values, which leaves its expectation and
///          takes out the noise a large mean would add)
///   E_j  = 1/(2m) sum_i (f(A_i) - f(AB^(j)_i))^2             (Jansen 1999)
///   S_j  = V_j / V,  ST_j = E_j / V.
/// The estimates are unbiased for V_j and E_j; S_j may come out slightly negative and
/// ST_j above 1 from sampling error. Their intervals are percentile bootstrap intervals
/// over the samples (the D + 2 values of a sample stay together).
///
/// Everything is deterministic: the Sobol sequence has no seed, the bootstrap draws from
/// RandomStream(seed, kSobolBootstrapStreamId). Undefined quantities are quiet NaN.
namespace deltabench::bench {

/// The n x d matrices A (first d coordinates) and B (last d coordinates) of the first n
/// points of Boost.Random's 2d-dimensional Sobol sequence (boost::random::sobol), the
/// origin excluded: the first point is (1/2, ..., 1/2), then for d = 1 the rows of A are
/// 0.5, 0.75, 0.25, 0.375, 0.875, ... and those of B 0.5, 0.25, 0.75, 0.375, 0.875, ...
/// Each coordinate is in (0, 1) (taken from the top 53 bits of the sequence's 64-bit
/// integers, exact for every n the sequence can reach in practice). Deterministic.
/// Throws std::invalid_argument if n < 2, d < 1, 2d exceeds the sequence's 3667
/// dimensions (d > 1833) or a pointer is null.
void SobolMatrices(std::int64_t n, int d, std::vector<std::vector<double>>* a,
                   std::vector<std::vector<double>>* b);

/// The n (d + 2) points of the Saltelli design in the row layout above (A_i, B_i, then
/// AB^(0)_i ... AB^(d-1)_i for each sample i). Throws std::invalid_argument if A and B
/// differ in size, are empty, or a row does not have the d columns of the first row of A.
std::vector<std::vector<double>> SaltelliPoints(const std::vector<std::vector<double>>& a,
                                                const std::vector<std::vector<double>>& b);

/// Indices of one factor with their bootstrap intervals (NaN when undefined).
struct SobolIndex {
  double first{std::numeric_limits<double>::quiet_NaN()};     // first-order index S_j
  double first_lo{std::numeric_limits<double>::quiet_NaN()};  // its interval
  double first_hi{std::numeric_limits<double>::quiet_NaN()};
  double total{std::numeric_limits<double>::quiet_NaN()};     // total-effect index ST_j
  double total_lo{std::numeric_limits<double>::quiet_NaN()};  // its interval
  double total_hi{std::numeric_limits<double>::quiet_NaN()};
};

/// Result of EstimateSobol.
struct SobolAnalysis {
  std::vector<SobolIndex> factors;  // D entries, in the order of the AB^(j) rows
  std::int64_t samples{0};          // n given
  std::int64_t used{0};             // samples whose D + 2 values were all finite
  double mean{std::numeric_limits<double>::quiet_NaN()};      // of f over A and B rows used
  double variance{std::numeric_limits<double>::quiet_NaN()};  // V, divisor 2 used - 1
  double level{0.95};                                         // confidence level
  int resamples{0};                                           // bootstrap resamples
};

/// Stream id under the caller's seed used by the bootstrap of EstimateSobol.
inline constexpr std::uint64_t kSobolBootstrapStreamId = 0x736f626f6c626f6fULL;  // "sobolboo"

/// Sobol indices of the D factors from the n (D + 2) values `y` of the Saltelli design
/// (row layout above). A sample with a NaN or +-inf value among its D + 2 (a failed
/// episode) is dropped as a whole and not counted in `used`. Point estimates are the
/// formulas above over the used samples; the interval of each index is the percentile
/// interval (Quantile, type 7, at (1 - level)/2 and (1 + level)/2) of `resamples`
/// replicates, each recomputed from `used` samples drawn with replacement (uniform
/// indices without modulo bias from RandomStream(seed, kSobolBootstrapStreamId)).
/// Replicates whose variance is 0 (all drawn values equal) are left out of the quantiles.
/// Everything is NaN when used < 2 or V = 0; the interval is NaN when fewer than 2
/// replicates are defined. Cost: O(resamples n D) besides the evaluations. Same inputs
/// and seed give the same bytes. Throws std::invalid_argument if n < 2, D < 1,
/// y.size() != n (D + 2), resamples < 1 or level is not in (0, 1).
SobolAnalysis EstimateSobol(const std::vector<double>& y, std::int64_t n, int D, int resamples,
                            std::uint64_t seed, double level = 0.95);

}  // namespace deltabench::bench
