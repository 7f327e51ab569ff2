#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "bench/studies/design_run.h"
#include "bench/studies/search.h"

/// `deltabench falsify`: the worst case of a metric within stated bounds of structured
/// disturbances and scenario keys, under a budget of episodes.
///
/// Every evaluation flies the same episode seed (the wind, turbulence and sensor noise of
/// episode 0 of the master seed: EpisodeSeed(seed, 0)), so the objective is a deterministic
/// function of the searched values and the worst case replays exactly with `run`. The
/// search (bench/studies/search.h): a space-filling stage of Sobol points, then NLopt
/// local searches from the best of them in lockstep, one design batch per round
/// (DIR/rounds/NNN: workers, --resume replays the finished rounds). A failed flight is the
/// worst case of all: with --stop-on-failure (the default) the search ends there.
namespace deltabench::bench {

struct FalsifySpec {
  std::vector<BoundedKey> search;
  MetricGoal objective;
  SearchOptions options;  ///< maximize follows objective.maximize
};

/// Runs the search into `out_dir` and writes history.csv (every evaluation), falsify.md,
/// worst_case.events (the worst case's disturbances as an event script, its replay
/// command in the comments), worst_case.json (its values, seed, metric, status and the
/// replay command), history.png and manifest.json; prints the worst case and its replay
/// command to `out`. Returns the exit code. Throws InputError for bad input before
/// anything is written, std::runtime_error when episodes were lost.
int RunFalsify(const AnalysisContext& context, const FalsifySpec& spec, const std::string& out_dir,
               const std::vector<std::string>& sets, std::ostream& out);

}  // namespace deltabench::bench
