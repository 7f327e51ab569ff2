#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bench/io/errors.h"
#include "bench/io/output_dir.h"
#include "bench/montecarlo/batch.h"
#include "bench/montecarlo/design.h"
#include "bench/montecarlo/episode_table.h"

/// What the robustness analyses share: the scenario they fly, their factors, the batches of
/// their designs and how they read an episode's outcome.
namespace deltabench::bench {

/// The scenario an analysis flies and how.
struct AnalysisContext {
  std::string config_path;
  BatchScenario scenario;  ///< the config with --set and its randomisation
  BatchOptions options;    ///< jobs, seed, resume, time limit, ... (episodes: per design)
  /// Keys held at one value in every design row (`--fix KEY=VALUE`): disturbance
  /// parameters (they have no --set) and scenario keys alike.
  std::vector<std::pair<DesignKey, double>> fixed;
};

/// Parses "KEY=VALUE" of `option` (--fix) into a design key and its number, checked against
/// `config`. Throws InputError naming the option, key and value.
std::pair<DesignKey, double> ParseFixedKey(const std::string& text, const std::string& option,
                                           const ScenarioConfig& config);

/// Parses "KEY=LO:HI" (LO < HI) of `option` (--search, --x, --y): the key and its bounds, each
/// bound checked against `config` (DesignKey::Check). Throws InputError naming the option.
struct BoundedKey {
  DesignKey key;
  double lo{0.0};
  double hi{0.0};
  std::string origin;  ///< "--search gust.amplitude=0:5"
  std::string option;  ///< how the caller names it: "--search"
};
BoundedKey ParseBoundedKey(const std::string& text, const std::string& option,
                           const ScenarioConfig& config);

/// An objective or failure criterion on one metric: "max:base_max_error", "min:ee_rmse"
/// (falsify), "base_max_error>0.3" (envelope's --fail-if).
struct MetricGoal {
  std::string metric;
  bool maximize{true};
  double threshold{0.0};  ///< for a criterion
};
MetricGoal ParseObjective(const std::string& text, const std::string& option);
MetricGoal ParseFailIf(const std::string& text, const std::string& option);

/// The design rows of the fixed keys added to `design` (their columns after its own).
/// Throws OptionError "fixed KEY: ..." when a fixed key is also a design key.
void AddFixedColumns(const AnalysisContext& context, EpisodeDesign* design);

/// Checks a design against the scenario before anything runs: no key of it is randomised
/// (InputError: a key is either a factor or drawn), and its first and last rows and the
/// rows of `corners` (each a full row) build a valid episode (ValidateScenario and the
/// events' sequence), so that a factor range the scenario cannot fly is an input error and
/// not a batch of failed rows.
void CheckDesign(const AnalysisContext& context, const EpisodeDesign& design,
                 const std::vector<std::vector<double>>& corners = {});

/// Throws InputError under an MPI launch of more than one rank: an adaptive analysis
/// (envelope, falsify) needs every result of a round before the next.
void RequireOneProcess();

/// One finished design batch.
struct DesignBatch {
  std::string dir;
  EpisodeTable table;
  std::int64_t ran{0};   ///< episodes flown by this invocation
  std::int64_t lost{0};  ///< rows lost to the bench or the machine
  bool root{true};       ///< false on an MPI rank other than 0 (no table)
};

/// Flies `design` as one batch cell (bench/montecarlo/batch.h) into `dir`: worker
/// processes, time limits, --resume, and with `allow_mpi` the MPI ranks of an mpirun
/// launch (one pass over the ranks); the shards of context.options. Throws what RunBatches
/// throws; InputError under an MPI launch of more than one rank without `allow_mpi` (an
/// adaptive analysis needs every result before its next round).
DesignBatch RunDesign(const AnalysisContext& context, std::shared_ptr<const EpisodeDesign> design,
                      const std::string& dir, bool allow_mpi);

/// The directory of round `round` of an adaptive analysis: OUT/rounds/NN, the number
/// zero-padded to `digits`.
std::string RoundDir(const std::string& out_dir, int round, int digits);

/// Throws std::runtime_error naming the directory and the way on (--resume) when episodes
/// of `batch` were lost to the bench or the machine.
void RequireComplete(const DesignBatch& batch);

/// The InputError of a bad option of an analysis, by its field (the name of the option's
/// field in the analysis's spec or options: "samples", "budget"): the message "FIELD" + `rest`
/// ("samples 1: expected ..."), key() FIELD, so that a caller names the option as its user
/// knows it (the CLI: "--samples 1: expected ...", bench/cli/mc_options.h).
InputError OptionError(const std::string& field, const std::string& rest);

/// The OptionError of an option check "PREFIX: FIELD ..." (std::invalid_argument of
/// ValidateEnvelopeOptions, ValidateSearch): the message without PREFIX, key() FIELD.
InputError OptionError(const std::invalid_argument& e, const std::string& prefix);

/// Locks `out_dir` as an output of `kind` for `command` (bench/io/output_dir.h) and writes
/// its start manifest (WriteStartManifest) unless it has a manifest already.
std::shared_ptr<const OutputDirLock> LockAnalysisDir(const std::string& out_dir, OutputKind kind,
                                                     const BatchOptions& options);

}  // namespace deltabench::bench
