#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "bench/montecarlo/design.h"
#include "bench/montecarlo/randomize.h"
#include "bench/studies/design_run.h"

/// `deltabench sensitivity`: global (variance-based) sensitivity indices of episode metrics
/// with respect to randomised factors.
///
/// The design is Saltelli's: two quasi-random matrices A and B of `samples` rows (the
/// Sobol sequence of dimension 2 d, bench/stats/sobol.h), mapped through each factor's
/// distribution (inverse CDF), and for every factor j the matrix AB^j (A with column j of
/// B); `samples` (d + 2) episodes in all. The wind, turbulence and sensor-noise
/// realisation (the episode seed) is one more factor, "noise", unless --noise fixed: rows
/// A_i and AB^j_i fly the seed of A_i, B_i the seed of B_i, and AB^noise_i (A_i's values
/// with B_i's seed) measures what the realisation alone contributes; so the indices of the
/// factors and of the noise share one variance and add up. With --noise fixed every
/// episode flies one seed: the indices of a deterministic model at that realisation.
///
/// First-order indices S_j (Saltelli et al. 2010) and total-effect indices S_Tj (Jansen
/// 1999) per metric, with percentile bootstrap intervals over the samples. A sample whose
/// episodes did not all fly to their end (a failed flight has no metric) is left out and
/// counted: the indices are then of the metric among the samples that did not fail.
namespace deltabench::bench {

/// One factor: a design key and its distribution.
struct SensitivityFactor {
  DesignKey key;
  Distribution dist;
  std::string origin;  ///< "--factor wind.speed=uniform(0,5)"
};

/// Parses "KEY=DIST" of `option` (--factor): a design key (a numeric scenario key or a
/// disturbance parameter) and a numeric distribution of bench/montecarlo/randomize.h
/// (uniform, normal, lognormal, with min= / max=), whose support the key must accept
/// (an untruncated normal at mu +- 6 sigma). Throws InputError naming the option and key.
SensitivityFactor ParseSensitivityFactor(const std::string& text, const std::string& option,
                                         const ScenarioConfig& config);

struct SensitivityOptions {
  std::vector<SensitivityFactor> factors;
  std::vector<std::string> metrics;  ///< metrics of MetricList; the first is plotted first
  std::int64_t samples{0};           ///< Saltelli base samples N, >= 2
  bool noise_factor{true};           ///< the seed as a factor (else one seed for all)
  int resamples{1000};               ///< bootstrap resamples
  double level{0.95};                ///< of the intervals
};

/// The episodes a design needs: samples (factors + noise + 2).
std::int64_t SensitivityEpisodes(const SensitivityOptions& options);

/// The design (its rows in the order of bench/stats/sobol.h, the fixed keys after the
/// factors' columns).
EpisodeDesign SensitivityDesign(const AnalysisContext& context, const SensitivityOptions& options);

/// Flies the design into OUT/design (a batch directory: --resume, shards, MPI) and writes
/// OUT/sensitivity.csv (one row per metric and factor: S_j, S_Tj and their intervals,
/// samples used, mean and variance), OUT/sensitivity.md (the tables), OUT/sensitivity_<metric>.png
/// (bars with CI whiskers) and OUT/manifest.json; prints the tables to `out`. With a shard
/// (context.options.shard_count) only the shard's episodes fly and nothing else is written
/// (merge the shards' design directories into OUT/design, then run again with --resume).
/// Returns the exit code. Throws InputError for bad input (before anything is written) and
/// std::runtime_error when episodes were lost (--resume).
int RunSensitivity(const AnalysisContext& context, const SensitivityOptions& options,
                   const std::string& out_dir, std::ostream& out);

}  // namespace deltabench::bench
