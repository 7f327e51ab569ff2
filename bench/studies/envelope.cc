#include "bench/studies/envelope.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace deltabench::bench {
namespace {

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("envelope: " + field + " " + what);
}

void CheckRange(const EnvelopeRange& r, const std::string& name) {
  Require(std::isfinite(r.lo) && std::isfinite(r.hi), name, "range must be finite");
  Require(r.lo < r.hi, name, "range needs lo < hi");
}

}  // namespace

void ValidateEnvelopeOptions(const EnvelopeOptions& o) {
  Require(o.initial >= 2 && o.initial <= kEnvelopeMaxGrid, "initial",
          "must be in [2, " + std::to_string(kEnvelopeMaxGrid) + "]");
  Require(o.max_level >= 0, "max_level", "must be >= 0");
  Require(o.max_level < 31 &&
              static_cast<std::int64_t>(o.initial) << o.max_level <= kEnvelopeMaxGrid,
          "max_level", "gives a finest grid over " + std::to_string(kEnvelopeMaxGrid) +
                           " cells per axis (initial * 2^max_level)");
  Require(o.episodes >= 1, "episodes", "must be >= 1");
  Require(o.extra_episodes >= 0, "extra_episodes", "must be >= 0");
  Require(o.max_cell_episodes >= o.episodes, "max_cell_episodes", "must be >= episodes");
  Require(o.p_low > 0.0 && o.p_low < 1.0, "p_low", "must be in (0, 1)");
  Require(o.p_high > 0.0 && o.p_high < 1.0, "p_high", "must be in (0, 1)");
  Require(o.p_low < o.p_high, "p_low", "must be below p_high");
  Require(o.level > 0.0 && o.level < 1.0, "level", "must be in (0, 1)");
  Require(o.budget >= 0, "budget", "must be >= 0");
  const std::int64_t first =
      static_cast<std::int64_t>(o.initial) * o.initial * static_cast<std::int64_t>(o.episodes);
  Require(o.budget == 0 || o.budget >= first, "budget",
          "must cover round 0 (initial^2 * episodes = " + std::to_string(first) + ")");
}

namespace {

// a cell's extent in finest-grid units: [i0, i0 + size) x [j0, j0 + size)
struct GridBox {
  int i0{0};
  int j0{0};
  int size{0};
};

// what a round does to one leaf
struct Action {
  std::size_t cell{0};
  bool refine{false};       // split in four (else: more episodes)
  std::int64_t episodes{0}; // episodes this action flies
};

void Tally(EnvelopeCell& c, double level) {
  c.p = c.trials > 0 ? static_cast<double>(c.failures) / static_cast<double>(c.trials)
                     : std::numeric_limits<double>::quiet_NaN();
  c.ci = WilsonInterval(c.failures, c.trials, level);
}

// owner[j * side + i]: the leaf covering finest cell (i, j)
std::vector<std::size_t> Owners(const std::vector<EnvelopeCell>& cells,
                                const std::vector<GridBox>& boxes, int side) {
  std::vector<std::size_t> owner(static_cast<std::size_t>(side) * side, 0);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (!cells[k].leaf) continue;
    const GridBox& b = boxes[k];
    for (int j = b.j0; j < b.j0 + b.size; ++j) {
      for (int i = b.i0; i < b.i0 + b.size; ++i) {
        owner[static_cast<std::size_t>(j) * side + i] = k;
      }
    }
  }
  return owner;
}

// the finest-grid boxes of the cells of a result, rebuilt from their coordinates
std::vector<GridBox> Boxes(const EnvelopeResult& r) {
  const int side = r.initial << r.max_level;
  const double wx = (r.x.hi - r.x.lo) / side;
  const double wy = (r.y.hi - r.y.lo) / side;
  std::vector<GridBox> boxes;
  boxes.reserve(r.cells.size());
  for (const EnvelopeCell& c : r.cells) {
    GridBox b;
    b.size = 1 << (r.max_level - c.level);
    b.i0 = static_cast<int>(std::lround((c.x0 - r.x.lo) / wx));
    b.j0 = static_cast<int>(std::lround((c.y0 - r.y.lo) / wy));
    boxes.push_back(b);
  }
  return boxes;
}

double GridEdge(const EnvelopeRange& r, int side, int i) {
  return i == side ? r.hi : r.lo + (r.hi - r.lo) * static_cast<double>(i) / side;
}

}  // namespace

bool EnvelopeUndecided(const EnvelopeCell& cell, double p_low, double p_high) {
  if (cell.trials <= 0) return true;
  return !(cell.ci.hi < p_low) && !(cell.ci.lo > p_high);
}

namespace {

// The map as it is built: its cells (with their finest-grid boxes) and the rounds that
// fly their episodes.
class EnvelopeMapper {
 public:
  EnvelopeMapper(EnvelopeRange x, EnvelopeRange y, const EnvelopeOptions& options,
                 const EnvelopeEvaluator& evaluate)
      : options_(options), evaluate_(evaluate), side_(options.initial << options.max_level) {
    result_.x = x;
    result_.y = y;
    result_.initial = options.initial;
    result_.max_level = options.max_level;
  }

  EnvelopeResult Map() {
    FlyInitialGrid();
    for (int round = 1;; ++round) {
      std::vector<Action> actions = PlanActions(BoundaryBeside());
      if (actions.empty()) {
        result_.stop_reason =
            "done: every leaf is decided, or at max_level with max_cell_episodes (or no "
            "extra_episodes), and no leaf below max_level has the 50 % boundary beside it";
        break;
      }
      KeepWithinBudget(&actions, round);
      const std::vector<EnvelopeQuery> queries = Apply(actions, round);
      if (!queries.empty()) Fly(queries, round);
      if (!result_.stop_reason.empty()) break;
    }
    return result_;
  }

 private:
  void AddCell(const GridBox& b, int level, int round) {
    EnvelopeCell c;
    c.x0 = GridEdge(result_.x, side_, b.i0);
    c.x1 = GridEdge(result_.x, side_, b.i0 + b.size);
    c.y0 = GridEdge(result_.y, side_, b.j0);
    c.y1 = GridEdge(result_.y, side_, b.j0 + b.size);
    c.level = level;
    c.round = round;
    Tally(c, options_.level);
    result_.cells.push_back(c);
    boxes_.push_back(b);
  }

  // `episodes` queries at the centre of cell k, numbered from `first`
  void AddQueries(std::size_t k, std::int64_t first, std::int64_t episodes,
                  std::vector<EnvelopeQuery>* queries) const {
    const EnvelopeCell& c = result_.cells[k];
    for (std::int64_t e = 0; e < episodes; ++e) {
      queries->push_back(EnvelopeQuery{k, 0.5 * (c.x0 + c.x1), 0.5 * (c.y0 + c.y1), first + e});
    }
  }

  void Fly(const std::vector<EnvelopeQuery>& queries, int round) {
    const std::vector<bool> failed = evaluate_(queries, round);
    if (failed.size() != queries.size()) {
      throw std::runtime_error("envelope: the evaluator returned " +
                               std::to_string(failed.size()) + " outcomes for " +
                               std::to_string(queries.size()) + " queries in round " +
                               std::to_string(round));
    }
    for (std::size_t q = 0; q < queries.size(); ++q) {
      EnvelopeCell& c = result_.cells[queries[q].cell];
      ++c.trials;
      if (failed[q]) ++c.failures;
    }
    for (const EnvelopeQuery& q : queries) Tally(result_.cells[q.cell], options_.level);
    result_.episodes += static_cast<std::int64_t>(queries.size());
    result_.rounds = round + 1;
  }

  // round 0: the initial grid
  void FlyInitialGrid() {
    const int size = 1 << options_.max_level;
    for (int j = 0; j < options_.initial; ++j) {
      for (int i = 0; i < options_.initial; ++i) AddCell(GridBox{i * size, j * size, size}, 0, 0);
    }
    std::vector<EnvelopeQuery> queries;
    for (std::size_t k = 0; k < result_.cells.size(); ++k)
      AddQueries(k, 0, options_.episodes, &queries);
    Fly(queries, 0);
  }

  // which leaves the boundary passes beside, from the leaves as they stand
  std::vector<char> BoundaryBeside() const {
    const std::vector<std::size_t> owner = Owners(result_.cells, boxes_, side_);
    std::vector<char> beside(result_.cells.size(), 0);
    const auto compare = [&](std::size_t a, std::size_t b) {
      if (a == b) return;
      if ((result_.cells[a].p >= 0.5) != (result_.cells[b].p >= 0.5)) beside[a] = beside[b] = 1;
    };
    const int side = side_;
    for (int j = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i) {
        const std::size_t here = owner[static_cast<std::size_t>(j) * side + i];
        if (i + 1 < side) compare(here, owner[static_cast<std::size_t>(j) * side + i + 1]);
        if (j + 1 < side) compare(here, owner[static_cast<std::size_t>(j + 1) * side + i]);
      }
    }
    return beside;
  }

  // what this round does to each leaf: split the undecided ones and those beside the
  // boundary, more episodes in the undecided ones at max_level
  std::vector<Action> PlanActions(const std::vector<char>& beside) const {
    std::vector<Action> actions;
    for (std::size_t k = 0; k < result_.cells.size(); ++k) {
      const EnvelopeCell& c = result_.cells[k];
      if (!c.leaf) continue;
      const bool undecided = EnvelopeUndecided(c, options_.p_low, options_.p_high);
      if (c.level < options_.max_level && (undecided || beside[k])) {
        actions.push_back(Action{k, true, 4 * static_cast<std::int64_t>(options_.episodes)});
      } else if (c.level == options_.max_level && undecided) {
        const std::int64_t more =
            std::min<std::int64_t>(options_.extra_episodes, options_.max_cell_episodes - c.trials);
        if (more > 0) actions.push_back(Action{k, false, more});
      }
    }
    return actions;
  }

  // the first actions that the budget covers; the stop reason when they are not all
  void KeepWithinBudget(std::vector<Action>* actions, int round) {
    if (options_.budget <= 0) return;
    std::int64_t planned = 0;
    for (const Action& a : *actions) planned += a.episodes;
    const std::int64_t left = options_.budget - result_.episodes;
    std::int64_t sum = 0;
    std::size_t take = 0;
    while (take < actions->size() && sum + (*actions)[take].episodes <= left) {
      sum += (*actions)[take].episodes;
      ++take;
    }
    if (take < actions->size()) {
      result_.stop_reason = "budget: round " + std::to_string(round) + " planned " +
                            std::to_string(planned) + " episodes in " +
                            std::to_string(actions->size()) + " actions; " + std::to_string(left) +
                            " were left of " + std::to_string(options_.budget) + ", so its first " +
                            std::to_string(take) + " actions (" + std::to_string(sum) +
                            " episodes) were flown and it stopped";
    }
    actions->resize(take);
  }

  // splits the leaves to refine; returns the queries of the round
  std::vector<EnvelopeQuery> Apply(const std::vector<Action>& actions, int round) {
    std::vector<EnvelopeQuery> queries;
    for (const Action& a : actions) {
      if (!a.refine) {
        AddQueries(a.cell, result_.cells[a.cell].trials, a.episodes, &queries);
        continue;
      }
      result_.cells[a.cell].leaf = false;
      const GridBox parent = boxes_[a.cell];
      const int level = result_.cells[a.cell].level + 1;
      const int half = parent.size / 2;
      for (int dj = 0; dj < 2; ++dj) {
        for (int di = 0; di < 2; ++di) {
          AddCell(GridBox{parent.i0 + di * half, parent.j0 + dj * half, half}, level, round);
          AddQueries(result_.cells.size() - 1, 0, options_.episodes, &queries);
        }
      }
    }
    return queries;
  }

  const EnvelopeOptions& options_;
  const EnvelopeEvaluator& evaluate_;
  const int side_;
  EnvelopeResult result_;
  std::vector<GridBox> boxes_;
};

}  // namespace

EnvelopeResult MapEnvelope(EnvelopeRange x, EnvelopeRange y, const EnvelopeOptions& options,
                           const EnvelopeEvaluator& evaluate) {
  CheckRange(x, "x");
  CheckRange(y, "y");
  ValidateEnvelopeOptions(options);
  Require(static_cast<bool>(evaluate), "evaluate", "must be a callable");
  return EnvelopeMapper(x, y, options, evaluate).Map();
}

std::vector<double> EnvelopeFinestGrid(const EnvelopeResult& result) {
  if (result.cells.empty()) return {};
  Require(result.initial >= 2 && result.max_level >= 0 && result.max_level < 31 &&
              static_cast<std::int64_t>(result.initial) << result.max_level <= kEnvelopeMaxGrid,
          "result", "has no valid grid (initial, max_level)");
  const int side = result.initial << result.max_level;
  const std::vector<std::size_t> owner = Owners(result.cells, Boxes(result), side);
  std::vector<double> grid(owner.size());
  for (std::size_t n = 0; n < owner.size(); ++n) grid[n] = result.cells[owner[n]].p;
  return grid;
}

namespace {

using Line = std::vector<std::array<double, 2>>;
using Segment = std::array<std::int64_t, 2>;  // the ids of the two edges a segment joins

// The points the contour is traced on: a ring on the border plus the finest cell centres,
// m = side + 2 per axis, each with the value of the finest cell it lies in (or beside).
// Edge ids: 2 (b m + a) the edge from point (a, b) to (a + 1, b); + 1 to (a, b + 1).
struct ContourGrid {
  ContourGrid(const EnvelopeResult& r, double contour_level)
      : result(r),
        grid(EnvelopeFinestGrid(r)),
        side(r.initial << r.max_level),
        m(side + 2),
        level(contour_level) {}

  [[nodiscard]] double Coordinate(const EnvelopeRange& r, int a) const {
    if (a == 0) return r.lo;
    if (a == side + 1) return r.hi;
    return r.lo + (r.hi - r.lo) * (static_cast<double>(a) - 0.5) / side;
  }
  [[nodiscard]] double Value(int a, int b) const {
    const int i = std::clamp(a - 1, 0, side - 1);
    const int j = std::clamp(b - 1, 0, side - 1);
    return grid[static_cast<std::size_t>(j) * side + i];
  }
  [[nodiscard]] bool Inside(int a, int b) const { return Value(a, b) >= level; }
  // where the contour crosses edge `id`
  [[nodiscard]] std::array<double, 2> Crossing(std::int64_t id) const {
    const int a = static_cast<int>((id / 2) % m);
    const int b = static_cast<int>((id / 2) / m);
    const int a2 = id % 2 == 0 ? a + 1 : a;
    const int b2 = id % 2 == 0 ? b : b + 1;
    const double v1 = Value(a, b);
    const double v2 = Value(a2, b2);
    const double t = (level - v1) / (v2 - v1);
    const double x1 = Coordinate(result.x, a);
    const double y1 = Coordinate(result.y, b);
    return {x1 + t * (Coordinate(result.x, a2) - x1), y1 + t * (Coordinate(result.y, b2) - y1)};
  }

  const EnvelopeResult& result;
  const std::vector<double> grid;
  const int side;
  const int m;
  const double level;
};

// The segments of the contour in the square with corner (a, b) (marching squares).
void SquareSegments(const ContourGrid& g, int a, int b, std::vector<Segment>* segments) {
  const double v[4] = {g.Value(a, b), g.Value(a + 1, b), g.Value(a + 1, b + 1), g.Value(a, b + 1)};
  if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]))) {
    return;
  }
  const bool in[4] = {g.Inside(a, b), g.Inside(a + 1, b), g.Inside(a + 1, b + 1),
                      g.Inside(a, b + 1)};
  const std::int64_t base = 2 * (static_cast<std::int64_t>(b) * g.m + a);
  // the square's sides: bottom, right, top, left (side s joins corners s and s + 1)
  const std::int64_t edge[4] = {base, base + 2 + 1, base + 2 * g.m, base + 1};
  std::vector<int> cut;
  for (int s = 0; s < 4; ++s) {
    if (in[s] != in[(s + 1) % 4]) cut.push_back(s);
  }
  if (cut.size() == 2) {
    segments->push_back({edge[cut[0]], edge[cut[1]]});
  } else if (cut.size() == 4) {
    // a saddle: corners 0 and 2 on one side, 1 and 3 on the other
    const bool centre = 0.25 * (v[0] + v[1] + v[2] + v[3]) >= g.level;
    if (centre == in[0]) {  // 0 and 2 joined through the centre: cut off 1 and 3
      segments->push_back({edge[0], edge[1]});
      segments->push_back({edge[2], edge[3]});
    } else {  // cut off 0 and 2
      segments->push_back({edge[3], edge[0]});
      segments->push_back({edge[1], edge[2]});
    }
  }
}

// The segments joined at their shared edges (each edge has one or two segments) into
// lines: the open lines from an end first, then the closed ones.
std::vector<Line> JoinSegments(const ContourGrid& g, const std::vector<Segment>& segments) {
  std::vector<Line> lines;
  std::unordered_map<std::int64_t, std::array<int, 2>> at;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    for (const std::int64_t e : segments[s]) {
      auto it = at.emplace(e, std::array<int, 2>{-1, -1}).first;
      (it->second[0] < 0 ? it->second[0] : it->second[1]) = static_cast<int>(s);
    }
  }
  std::vector<char> used(segments.size(), 0);
  const auto walk = [&](int s, std::int64_t from) {
    Line line{g.Crossing(from)};
    std::int64_t e = from;
    while (s >= 0 && !used[static_cast<std::size_t>(s)]) {
      used[static_cast<std::size_t>(s)] = 1;
      const auto& seg = segments[static_cast<std::size_t>(s)];
      e = seg[0] == e ? seg[1] : seg[0];
      const std::array<double, 2> p = g.Crossing(e);
      if (p != line.back()) line.push_back(p);
      const std::array<int, 2>& next = at.at(e);
      s = next[0] == s ? next[1] : next[0];
    }
    if (line.size() >= 2) lines.push_back(std::move(line));
  };
  const auto open_end = [&](std::int64_t e) { return at.at(e)[1] < 0; };
  for (std::size_t s = 0; s < segments.size(); ++s) {  // open lines, from an end
    if (used[s]) continue;
    if (open_end(segments[s][0])) {
      walk(static_cast<int>(s), segments[s][0]);
    } else if (open_end(segments[s][1])) {
      walk(static_cast<int>(s), segments[s][1]);
    }
  }
  for (std::size_t s = 0; s < segments.size(); ++s) {  // closed lines
    if (!used[s]) walk(static_cast<int>(s), segments[s][0]);
  }
  return lines;
}

}  // namespace

std::vector<std::vector<std::array<double, 2>>> ContourLines(const EnvelopeResult& result,
                                                             double level) {
  if (result.cells.empty() || !std::isfinite(level)) return {};
  const ContourGrid g(result, level);
  std::vector<Segment> segments;
  for (int b = 0; b + 1 < g.m; ++b) {
    for (int a = 0; a + 1 < g.m; ++a) SquareSegments(g, a, b, &segments);
  }
  return JoinSegments(g, segments);
}

}  // namespace deltabench::bench
