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

EnvelopeResult MapEnvelope(EnvelopeRange x, EnvelopeRange y, const EnvelopeOptions& options,
                           const EnvelopeEvaluator& evaluate) {
  CheckRange(x, "x");
  CheckRange(y, "y");
  ValidateEnvelopeOptions(options);
  Require(static_cast<bool>(evaluate), "evaluate", "must be a callable");

  EnvelopeResult result;
  result.x = x;
  result.y = y;
  result.initial = options.initial;
  result.max_level = options.max_level;
  const int side = options.initial << options.max_level;
  std::vector<GridBox> boxes;

  const auto add_cell = [&](const GridBox& b, int level, int round) {
    EnvelopeCell c;
    c.x0 = GridEdge(x, side, b.i0);
    c.x1 = GridEdge(x, side, b.i0 + b.size);
    c.y0 = GridEdge(y, side, b.j0);
    c.y1 = GridEdge(y, side, b.j0 + b.size);
    c.level = level;
    c.round = round;
    Tally(c, options.level);
    result.cells.push_back(c);
    boxes.push_back(b);
  };
  const auto query = [&](std::size_t k, std::int64_t episode) {
    const EnvelopeCell& c = result.cells[k];
    return EnvelopeQuery{k, 0.5 * (c.x0 + c.x1), 0.5 * (c.y0 + c.y1), episode};
  };
  const auto fly = [&](const std::vector<EnvelopeQuery>& queries, int round) {
    const std::vector<bool> failed = evaluate(queries, round);
    if (failed.size() != queries.size()) {
      throw std::runtime_error("envelope: the evaluator returned " +
                               std::to_string(failed.size()) + " outcomes for " +
                               std::to_string(queries.size()) + " queries in round " +
                               std::to_string(round));
    }
    for (std::size_t q = 0; q < queries.size(); ++q) {
      EnvelopeCell& c = result.cells[queries[q].cell];
      ++c.trials;
      if (failed[q]) ++c.failures;
    }
    for (const EnvelopeQuery& q : queries) Tally(result.cells[q.cell], options.level);
    result.episodes += static_cast<std::int64_t>(queries.size());
    result.rounds = round + 1;
  };

  // round 0: the initial grid
  {
    const int size = 1 << options.max_level;
    for (int j = 0; j < options.initial; ++j) {
      for (int i = 0; i < options.initial; ++i) add_cell(GridBox{i * size, j * size, size}, 0, 0);
    }
    std::vector<EnvelopeQuery> queries;
    for (std::size_t k = 0; k < result.cells.size(); ++k) {
      for (int e = 0; e < options.episodes; ++e) queries.push_back(query(k, e));
    }
    fly(queries, 0);
  }

  for (int round = 1;; ++round) {
    // which leaves the boundary passes beside, from the leaves as they stand
    const std::vector<std::size_t> owner = Owners(result.cells, boxes, side);
    std::vector<char> beside(result.cells.size(), 0);
    const auto compare = [&](std::size_t a, std::size_t b) {
      if (a == b) return;
      if ((result.cells[a].p >= 0.5) != (result.cells[b].p >= 0.5)) beside[a] = beside[b] = 1;
    };
    for (int j = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i) {
        const std::size_t here = owner[static_cast<std::size_t>(j) * side + i];
        if (i + 1 < side) compare(here, owner[static_cast<std::size_t>(j) * side + i + 1]);
        if (j + 1 < side) compare(here, owner[static_cast<std::size_t>(j + 1) * side + i]);
      }
    }

    std::vector<Action> actions;
    std::int64_t planned = 0;
    for (std::size_t k = 0; k < result.cells.size(); ++k) {
      const EnvelopeCell& c = result.cells[k];
      if (!c.leaf) continue;
      const bool undecided = EnvelopeUndecided(c, options.p_low, options.p_high);
      if (c.level < options.max_level && (undecided || beside[k])) {
        actions.push_back(Action{k, true, 4 * static_cast<std::int64_t>(options.episodes)});
      } else if (c.level == options.max_level && undecided) {
        const std::int64_t more = std::min<std::int64_t>(
            options.extra_episodes, options.max_cell_episodes - c.trials);
        if (more > 0) actions.push_back(Action{k, false, more});
      }
      if (!actions.empty() && actions.back().cell == k) planned += actions.back().episodes;
    }
    if (actions.empty()) {
      result.stop_reason =
          "done: every leaf is decided, or at max_level with max_cell_episodes (or no "
          "extra_episodes), and no leaf below max_level has the 50 % boundary beside it";
      break;
    }
    std::size_t take = actions.size();
    if (options.budget > 0) {
      const std::int64_t left = options.budget - result.episodes;
      std::int64_t sum = 0;
      take = 0;
      while (take < actions.size() && sum + actions[take].episodes <= left) {
        sum += actions[take].episodes;
        ++take;
      }
      if (take < actions.size()) {
        result.stop_reason = "budget: round " + std::to_string(round) + " planned " +
                             std::to_string(planned) + " episodes in " +
                             std::to_string(actions.size()) + " actions; " +
                             std::to_string(left) + " were left of " +
                             std::to_string(options.budget) + ", so its first " +
                             std::to_string(take) + " actions (" + std::to_string(sum) +
                             " episodes) were flown and it stopped";
      }
    }
    actions.resize(take);

    std::vector<EnvelopeQuery> queries;
    for (const Action& a : actions) {
      if (a.refine) {
        result.cells[a.cell].leaf = false;
        const GridBox parent = boxes[a.cell];
        const int level = result.cells[a.cell].level + 1;
        const int half = parent.size / 2;
        for (int dj = 0; dj < 2; ++dj) {
          for (int di = 0; di < 2; ++di) {
            add_cell(GridBox{parent.i0 + di * half, parent.j0 + dj * half, half}, level, round);
            const std::size_t child = result.cells.size() - 1;
            for (int e = 0; e < options.episodes; ++e) queries.push_back(query(child, e));
          }
        }
      } else {
        const std::int64_t first = result.cells[a.cell].trials;
        for (std::int64_t e = 0; e < a.episodes; ++e) queries.push_back(query(a.cell, first + e));
      }
    }
    if (!queries.empty()) fly(queries, round);
    if (!result.stop_reason.empty()) break;
  }
  return result;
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

std::vector<std::vector<std::array<double, 2>>> ContourLines(const EnvelopeResult& result,
                                                             double level) {
  std::vector<std::vector<std::array<double, 2>>> lines;
  if (result.cells.empty() || !std::isfinite(level)) return lines;
  const int side = result.initial << result.max_level;
  const std::vector<double> grid = EnvelopeFinestGrid(result);

  // points: a ring on the border plus the finest cell centres, m = side + 2 per axis
  const int m = side + 2;
  const auto coordinate = [side](const EnvelopeRange& r, int a) {
    if (a == 0) return r.lo;
    if (a == side + 1) return r.hi;
    return r.lo + (r.hi - r.lo) * (static_cast<double>(a) - 0.5) / side;
  };
  const auto value = [&](int a, int b) {
    const int i = std::clamp(a - 1, 0, side - 1);
    const int j = std::clamp(b - 1, 0, side - 1);
    return grid[static_cast<std::size_t>(j) * side + i];
  };
  const auto inside = [&](int a, int b) { return value(a, b) >= level; };

  // edge ids: 2 (b m + a) the edge from point (a, b) to (a + 1, b); + 1 to (a, b + 1)
  const auto crossing = [&](std::int64_t id) -> std::array<double, 2> {
    const int a = static_cast<int>((id / 2) % m);
    const int b = static_cast<int>((id / 2) / m);
    const int a2 = id % 2 == 0 ? a + 1 : a;
    const int b2 = id % 2 == 0 ? b : b + 1;
    const double v1 = value(a, b);
    const double v2 = value(a2, b2);
    const double t = (level - v1) / (v2 - v1);
    const double x1 = coordinate(result.x, a);
    const double y1 = coordinate(result.y, b);
    return {x1 + t * (coordinate(result.x, a2) - x1), y1 + t * (coordinate(result.y, b2) - y1)};
  };

  std::vector<std::array<std::int64_t, 2>> segments;
  for (int b = 0; b + 1 < m; ++b) {
    for (int a = 0; a + 1 < m; ++a) {
      const double v[4] = {value(a, b), value(a + 1, b), value(a + 1, b + 1), value(a, b + 1)};
      if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) &&
            std::isfinite(v[3]))) {
        continue;
      }
      const bool in[4] = {inside(a, b), inside(a + 1, b), inside(a + 1, b + 1),
                          inside(a, b + 1)};
      const std::int64_t base = 2 * (static_cast<std::int64_t>(b) * m + a);
      // the square's sides: bottom, right, top, left (side s joins corners s and s + 1)
      const std::int64_t edge[4] = {base, base + 2 + 1, base + 2 * m, base + 1};
      std::vector<int> cut;
      for (int s = 0; s < 4; ++s) {
        if (in[s] != in[(s + 1) % 4]) cut.push_back(s);
      }
      if (cut.size() == 2) {
        segments.push_back({edge[cut[0]], edge[cut[1]]});
      } else if (cut.size() == 4) {
        // a saddle: corners 0 and 2 on one side, 1 and 3 on the other
        const bool centre = 0.25 * (v[0] + v[1] + v[2] + v[3]) >= level;
        if (centre == in[0]) {  // 0 and 2 joined through the centre: cut off 1 and 3
          segments.push_back({edge[0], edge[1]});
          segments.push_back({edge[2], edge[3]});
        } else {  // cut off 0 and 2
          segments.push_back({edge[3], edge[0]});
          segments.push_back({edge[1], edge[2]});
        }
      }
    }
  }

  // join the segments at their shared edges (each edge has one or two segments)
  std::unordered_map<std::int64_t, std::array<int, 2>> at;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    for (const std::int64_t e : segments[s]) {
      auto it = at.emplace(e, std::array<int, 2>{-1, -1}).first;
      (it->second[0] < 0 ? it->second[0] : it->second[1]) = static_cast<int>(s);
    }
  }
  std::vector<char> used(segments.size(), 0);
  const auto walk = [&](int s, std::int64_t from) {
    std::vector<std::array<double, 2>> line{crossing(from)};
    std::int64_t e = from;
    while (s >= 0 && !used[static_cast<std::size_t>(s)]) {
      used[static_cast<std::size_t>(s)] = 1;
      const auto& seg = segments[static_cast<std::size_t>(s)];
      e = seg[0] == e ? seg[1] : seg[0];
      const std::array<double, 2> p = crossing(e);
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

}  // namespace deltabench::bench
