#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

/// Falsification: a search for the worst value of an episode metric over a box of
/// structured disturbances (gust amplitude, direction, onset, payload release time, a belief
/// mismatch, any numeric scenario key), under a budget of evaluations (episodes).
///
/// Two stages. First a space-filling exploration: the first points of the Sobol sequence
/// scaled to the bounds, all evaluated in one batch. Then `starts` derivative-free local
/// searches of NLopt from the best distinct explored points, run concurrently in lockstep:
/// each round every active search proposes one point and all proposed points are evaluated
/// in one batch. The evaluator flies a batch (in parallel workers, say) and is only ever
/// called from the thread that called `Falsify`.
///
/// Everything is deterministic: the Sobol sequence is not scrambled, NLopt's local
/// algorithms draw no random numbers, and the points of a round are ordered by the index of
/// the local search that proposed them, whatever the timing of the threads that run the
/// searches. The same dimensions, options and evaluator answers give the same history, bit
/// for bit.
namespace deltabench::bench {

/// One searched variable: its name (a scenario key; a column of history.csv) and its bounds.
/// The name is non-empty, unique within a search and holds no comma, quote or line break;
/// lo and hi are finite with lo < hi.
struct SearchDim {
  std::string name;
  double lo{0.0};
  double hi{1.0};
};

/// How to search. Every field is checked by `Falsify` (std::invalid_argument naming it).
struct SearchOptions {
  /// Evaluations in all (exploration plus local searches), >= 1. Answers taken from the
  /// history (a point asked again) cost nothing.
  std::int64_t budget{100};
  /// Share of the budget for the exploration, in (0, 1): round(budget * explore_fraction)
  /// points, at least `starts`, at least 1, at most `budget`.
  double explore_fraction{0.3};
  /// Local searches, >= 1, each from one of the best distinct explored points. Each runs on
  /// a thread of its own while the search lasts, so tens, not thousands.
  int starts{4};
  /// NLopt's local derivative-free algorithm: "bobyqa" (LN_BOBYQA), "cobyla" (LN_COBYLA),
  /// "neldermead" (LN_NELDERMEAD) or "sbplx" (LN_SBPLX).
  std::string algorithm{"bobyqa"};
  /// True: search for the largest value; false: for the smallest.
  bool maximize{true};
  /// Stop once an evaluation reaches this value (>= for maximize, <= for minimize; a failed
  /// evaluation reaches every threshold). NaN: no threshold.
  double threshold{std::numeric_limits<double>::quiet_NaN()};
  /// Stop at the first failed evaluation (a failure is the worst case there is).
  bool stop_on_failure{true};
  /// First step of each local search, in units of the width of each dimension's bounds, in
  /// (0, 0.5].
  double initial_step{0.1};
  /// A local search ends when its steps shrink below this, in units of the width of each
  /// dimension's bounds (NLopt's xtol_abs on the normalised variables), > 0.
  double xtol{1e-7};
};

/// What the evaluator says about one point. `failed`: the episode failed (crash, divergence,
/// a violated limit), `value` may then be NaN. A value that is not finite (NaN, +-inf) is
/// taken as a failure, since it cannot be ranked or handed to the local search.
struct SearchOutcome {
  double value{std::numeric_limits<double>::quiet_NaN()};
  bool failed{false};
};

/// One evaluated point of a search, as it appears in the history.
struct SearchEvaluation {
  std::int64_t index{0};  // position in the history, 0, 1, 2, ...
  int round{0};           // evaluator call that evaluated it (0 is the exploration)
  int stage{0};           // 0 exploration, 1 local search
  int start{-1};          // local search that proposed it (0 .. starts - 1); -1 in stage 0
  std::vector<double> x;  // the point, one value per dimension, within the bounds
  // the value as the evaluator answered it
  double value{std::numeric_limits<double>::quiet_NaN()};
  bool failed{false};  // failed, or a value that is not finite
};

/// A finished search.
struct SearchResult {
  /// Every evaluation, in the order of `index` (rounds in order; within a round, the
  /// exploration's points in Sobol order, the local searches' points by start index).
  std::vector<SearchEvaluation> history;
  /// Index of the worst case found: the first failed evaluation if there is one, otherwise
  /// the largest value (smallest when minimising), the earliest of equal values.
  std::int64_t best{-1};
  /// Why the search ended: "failure at evaluation N", "threshold reached at evaluation N",
  /// "budget spent (N evaluations)" or "local searches converged".
  std::string stop_reason;
};

/// Evaluates a batch of points (each one value per dimension, within the bounds) and
/// returns one outcome per point, in the same order. `round` numbers the calls 0, 1, 2, ...
/// Called only from the thread that called `Falsify`; an exception it throws ends the
/// search and comes out of `Falsify`.
/// Throws std::invalid_argument "falsify: FIELD ..." naming the field of bad dims or
/// options (what Falsify checks first).
void ValidateSearch(const std::vector<SearchDim>& dims, const SearchOptions& options);

using SearchEvaluator = std::function<std::vector<SearchOutcome>(
    const std::vector<std::vector<double>>& points, int round)>;

/// Searches the box `dims` for the worst case under `evaluate`, as described at the top of
/// this header.
///
/// Exploration (round 0): the first points of Boost's Sobol sequence of dimension
/// dims.size() (it starts after the origin), u in (0, 1)^d mapped to lo + u * (hi - lo).
///
/// Local searches: NLopt on the variables normalised to [0, 1], from the `starts` best
/// explored points (best as in SearchResult::best; points of equal coordinates count once;
/// fewer searches if there are fewer distinct points). One thread per search runs NLopt's
/// blocking loop; each round the calling thread waits until every active search has asked
/// for a point or ended, evaluates the asked points in one call and hands the answers back.
/// A point already in the history, or asked by a lower start in the same round, is answered
/// without evaluating it again. When a round asks for more new points than the budget has
/// left, the lowest starts get them and the others end. A failed evaluation is reported to
/// NLopt as the best finite value of the history so far plus the spread of its finite values
/// plus 1 (minus, when minimising), or +-1 when there is no finite value yet: better than
/// everything seen, so that the search moves towards the failure, and always finite.
///
/// Stops (after the round in which it happens): at the first failure if
/// `stop_on_failure`, at the first evaluation reaching `threshold`, when the budget is spent,
/// or when every local search has ended. Every search thread is stopped (nlopt::forced_stop)
/// and joined before `Falsify` returns or throws.
///
/// Throws std::invalid_argument (naming the field) for bad dims or options;
/// std::runtime_error if the evaluator returns the wrong number of outcomes; whatever the
/// evaluator throws.
SearchResult Falsify(const std::vector<SearchDim>& dims, const SearchOptions& options,
                     const SearchEvaluator& evaluate);

/// The history as CSV (history.csv): header "index,round,stage,start,<dim names>,value,failed",
/// one row per evaluation, numbers in the shortest form that reads back to the same bits
/// (common/number_text.h; NaN as "nan"), failed as 0 or 1. Throws std::invalid_argument if an
/// evaluation has not one coordinate per dimension.
std::string SearchHistoryCsv(const std::vector<SearchDim>& dims, const SearchResult& result);

}  // namespace deltabench::bench
