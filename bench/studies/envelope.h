#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "bench/stats/stats.h"

/// Failure envelope over two factors: the probability that an episode fails, mapped over
/// a rectangle of two factors (payload mass x mean wind speed, ...) by a quadtree that is
/// refined, round by round, where the failure probability is undecided or where the 50 %
/// boundary passes, so that episodes are spent near the boundary and not far from it.
///
/// The algorithm knows nothing of episodes: each round it hands an evaluator the list of
/// (cell, point, episode index) queries it wants flown and gets back one failed /
/// not-failed outcome per query. Everything is deterministic: the cells are stored in a
/// fixed order (the initial grid row-major, x fastest, then the children of each refined
/// cell appended in the order of their parents, each four row-major), the queries of a
/// round follow that order, and the evaluator is called once per round.
namespace deltabench::bench {

/// The range of one factor, lo < hi (both finite).
struct EnvelopeRange {
  double lo{0.0};
  double hi{1.0};
};

/// How the envelope is refined and how many episodes it may fly.
struct EnvelopeOptions {
  /// Cells per axis of the level-0 grid, >= 2.
  int initial{4};
  /// Deepest level, >= 0: a level-L cell has sides range / (initial * 2^L). The finest
  /// grid, initial * 2^max_level cells per axis, must be at most kEnvelopeMaxGrid.
  int max_level{3};
  /// Episodes flown in a new cell, >= 1.
  int episodes{8};
  /// Episodes added per round to an undecided leaf at max_level, >= 0 (0: never added).
  int extra_episodes{8};
  /// No cell gets more episodes than this, >= episodes.
  int max_cell_episodes{32};
  /// A cell is decided when its Wilson interval shows the failure probability below
  /// p_low (ci.hi < p_low) or above p_high (ci.lo > p_high), undecided otherwise;
  /// 0 < p_low < p_high < 1. A cell with n episodes can only be decided when
  /// z^2 / (n + z^2) < p_low (and likewise 1 - p_high), z = Phi^-1((1 + level) / 2): at
  /// n = 8 and 95 % this end is 0.325, so the defaults are 0.35 and 0.65 ("shown to be on
  /// one side of the 50 % boundary with a margin"); 0.05 / 0.95 need n >= 73.
  double p_low{0.35};
  double p_high{0.65};
  /// Most episodes in all, >= 0 (0: no limit but the rules above). When positive it must
  /// cover round 0 (initial^2 * episodes).
  std::int64_t budget{0};
  /// Confidence level of the Wilson intervals, in (0, 1).
  double level{0.95};
};

/// The largest finest grid (cells per axis) an envelope may reach.
inline constexpr int kEnvelopeMaxGrid = 1024;

/// One episode the envelope wants flown: the `episode`-th episode (0, 1, 2, ... over all
/// rounds) of cell `cell` (an index into EnvelopeResult::cells), at the cell's centre
/// (x, y). Episode k of every cell should be given the same random seed (common random
/// numbers across cells, so that neighbouring cells differ by the factors only).
struct EnvelopeQuery {
  std::size_t cell{0};
  double x{0.0};
  double y{0.0};
  std::int64_t episode{0};
};

/// One cell of the quadtree: [x0, x1] x [y0, y1] at `level`, its episodes' tallies and
/// the Wilson interval of its failure probability. A refined cell keeps its own tallies
/// (leaf = false); its four children cover it.
struct EnvelopeCell {
  double x0{0.0};
  double x1{0.0};
  double y0{0.0};
  double y1{0.0};
  int level{0};
  bool leaf{true};
  int round{0};  ///< the round it was created (and first flown) in
  std::int64_t trials{0};
  std::int64_t failures{0};
  /// failures / trials; NaN when trials = 0.
  double p{std::numeric_limits<double>::quiet_NaN()};
  /// WilsonInterval(failures, trials, options.level).
  Interval ci;
};

/// The mapped envelope.
struct EnvelopeResult {
  /// Every cell ever created, in the fixed order described above (parents before
  /// children); the leaves tile the rectangle.
  std::vector<EnvelopeCell> cells;
  EnvelopeRange x;
  EnvelopeRange y;
  int initial{0};    ///< options.initial
  int max_level{0};  ///< options.max_level
  int rounds{0};           ///< rounds flown (evaluator calls)
  std::int64_t episodes{0};  ///< episodes flown in all
  /// Why it stopped: "done: ..." when nothing was left to do, "budget: ..." when the next
  /// round did not fit the budget (then the round's leading actions that fit were flown,
  /// the rest left out, and the text says how many).
  std::string stop_reason;
};

/// Flies `queries` (round `round`, 0-based) and returns one outcome per query, in the
/// same order: true when that episode failed.
/// Throws std::invalid_argument "envelope: FIELD ..." naming the field of a bad option (what
/// MapEnvelope checks first).
void ValidateEnvelopeOptions(const EnvelopeOptions& options);

using EnvelopeEvaluator =
    std::function<std::vector<bool>(const std::vector<EnvelopeQuery>& queries, int round)>;

/// Maps the failure envelope over x x y.
///
/// Round 0 flies the initial x initial grid, `episodes` each. Each later round looks at
/// the leaves as the previous round left them and, for each leaf in cell order:
///  - refines it (four children, each flown with `episodes`) when its level is below
///    max_level and it is undecided (see p_low / p_high) or the 50 % boundary passes
///    between it and a leaf that shares a side with it (one has p >= 0.5, the other
///    p < 0.5);
///  - adds min(extra_episodes, max_cell_episodes - trials) episodes when it is at
///    max_level and undecided.
/// A round's queries are its actions in cell order, each cell's episodes in order. It
/// stops when a round has nothing to do, or when a round's episodes would pass the budget:
/// then the leading actions that fit whole are flown and it stops.
///
/// Throws std::invalid_argument naming the field for a bad range or option (or an empty
/// evaluator), std::runtime_error when the evaluator returns the wrong number of
/// outcomes.
EnvelopeResult MapEnvelope(EnvelopeRange x, EnvelopeRange y, const EnvelopeOptions& options,
                           const EnvelopeEvaluator& evaluate);

/// Whether `cell` is undecided under p_low / p_high (see EnvelopeOptions): its Wilson
/// interval reaches into [p_low, p_high]. True when it has no trials.
bool EnvelopeUndecided(const EnvelopeCell& cell, double p_low, double p_high);

/// The finest grid of an envelope: side = initial * 2^max_level cells per axis, value
/// j * side + i = p of the leaf covering finest cell (i, j) (i along x, j along y).
/// Empty when there are no cells; throws std::invalid_argument when initial and max_level
/// do not describe a grid.
std::vector<double> EnvelopeFinestGrid(const EnvelopeResult& result);

/// The `level` iso-line (e.g. 0.5) of the failure probability as polylines of (x, y)
/// points. Marching squares over the finest grid's cell centres, with a ring of points on
/// the rectangle's border that repeat their neighbour's value (so lines reach the border);
/// a crossing lies where the linear interpolation between two points equals `level`
/// (between leaves of p 0 and 1: on the side they share); a point counts as inside when
/// its value is >= level, and a saddle square is resolved by the mean of its corners.
/// Segments are joined into polylines (a closed one repeats its first point at the end),
/// in a fixed order. Empty when the line does not cross the map.
std::vector<std::vector<std::array<double, 2>>> ContourLines(const EnvelopeResult& result,
                                                             double level);

/// Labels of an envelope map.
struct EnvelopeMapSpec {
  std::string title;
  std::string x_label;  ///< with its unit, e.g. "payload mass [kg]"
  std::string y_label;  ///< with its unit
  std::string note;     ///< small text under the title
};

/// Draws the envelope to `png_path` (1200 x 900 px) through gnuplot: each leaf a rectangle
/// filled by its failure probability (0 light green to 1 dark red, a colour box labelled
/// "failure probability"), thin cell borders (so the refinement shows) and the 50 %
/// contour as a thick line. The script is written next to the PNG (".gp" in place of
/// ".png"), its data inline. Returns false, writing nothing, when gnuplot is not
/// installed; throws std::runtime_error when gnuplot fails on the script.
bool WriteEnvelopeMap(const EnvelopeResult& result, const EnvelopeMapSpec& spec,
                      const std::string& png_path);

}  // namespace deltabench::bench
