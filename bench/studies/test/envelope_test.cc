#include "bench/studies/envelope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/io/plot.h"
#include "bench/stats/stats.h"
#include "common/random_stream.h"

namespace deltabench::bench {
namespace {

// the failure boundary of the synthetic models: fail above y = g(x) on [0, 1]^2
double Boundary(double x) { return 0.3 + 0.4 * x * x; }

// distance from (x, y) to the curve y = g(x), x in [0, 1] (dense samples, then refined)
double DistanceToBoundary(double x, double y) {
  constexpr int kSamples = 4000;
  double best = INFINITY;
  int best_k = 0;
  for (int k = 0; k <= kSamples; ++k) {
    const double u = static_cast<double>(k) / kSamples;
    const double d = std::hypot(x - u, y - Boundary(u));
    if (d < best) {
      best = d;
      best_k = k;
    }
  }
  const double lo = std::max(0.0, (best_k - 1.0) / kSamples);
  const double hi = std::min(1.0, (best_k + 1.0) / kSamples);
  for (int k = 0; k <= 200; ++k) {
    const double u = lo + (hi - lo) * k / 200.0;
    best = std::min(best, std::hypot(x - u, y - Boundary(u)));
  }
  return best;
}

constexpr std::uint64_t kSeed = 20261217;

// deterministic: fails iff y > g(x)
std::vector<bool> Deterministic(const std::vector<EnvelopeQuery>& queries, int /*round*/) {
  std::vector<bool> out;
  for (const EnvelopeQuery& q : queries) out.push_back(q.y > Boundary(q.x));
  return out;
}

// stochastic: fails with probability logistic((y - g(x)) / 0.02); the uniform draw of
// episode k is the same in every cell (common random numbers, as the bench seeds episodes)
std::vector<bool> Stochastic(const std::vector<EnvelopeQuery>& queries, int /*round*/) {
  std::vector<bool> out;
  for (const EnvelopeQuery& q : queries) {
    RandomStream rng(kSeed, static_cast<std::uint64_t>(q.episode));
    const double p = 1.0 / (1.0 + std::exp(-(q.y - Boundary(q.x)) / 0.02));
    out.push_back(rng.Uniform() < p);
  }
  return out;
}

// fails iff x > 0.5
std::vector<bool> RightHalfFails(const std::vector<EnvelopeQuery>& queries, int /*round*/) {
  std::vector<bool> out;
  for (const EnvelopeQuery& q : queries) out.push_back(q.x > 0.5);
  return out;
}

EnvelopeRange Unit() { return EnvelopeRange{0.0, 1.0}; }

std::uint64_t Bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

void ExpectSame(const EnvelopeResult& a, const EnvelopeResult& b) {
  ASSERT_EQ(a.cells.size(), b.cells.size());
  EXPECT_EQ(a.rounds, b.rounds);
  EXPECT_EQ(a.episodes, b.episodes);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  for (std::size_t k = 0; k < a.cells.size(); ++k) {
    const EnvelopeCell& p = a.cells[k];
    const EnvelopeCell& q = b.cells[k];
    EXPECT_EQ(Bits(p.x0), Bits(q.x0));
    EXPECT_EQ(Bits(p.x1), Bits(q.x1));
    EXPECT_EQ(Bits(p.y0), Bits(q.y0));
    EXPECT_EQ(Bits(p.y1), Bits(q.y1));
    EXPECT_EQ(p.level, q.level);
    EXPECT_EQ(p.leaf, q.leaf);
    EXPECT_EQ(p.round, q.round);
    EXPECT_EQ(p.trials, q.trials);
    EXPECT_EQ(p.failures, q.failures);
    EXPECT_EQ(Bits(p.ci.lo), Bits(q.ci.lo));
    EXPECT_EQ(Bits(p.ci.hi), Bits(q.ci.hi));
  }
}

// what every envelope must satisfy: leaves tile the rectangle, tallies and intervals
// agree with the Wilson interval, episode counts respect the options
void ExpectConsistent(const EnvelopeResult& r, const EnvelopeOptions& o) {
  double area = 0.0;
  std::int64_t episodes = 0;
  for (const EnvelopeCell& c : r.cells) {
    episodes += c.trials;
    EXPECT_GE(c.trials, o.episodes);
    EXPECT_LE(c.trials, o.max_cell_episodes);
    EXPECT_DOUBLE_EQ(c.p, static_cast<double>(c.failures) / static_cast<double>(c.trials));
    const Interval w = WilsonInterval(c.failures, c.trials, o.level);
    EXPECT_EQ(Bits(c.ci.lo), Bits(w.lo));
    EXPECT_EQ(Bits(c.ci.hi), Bits(w.hi));
    EXPECT_EQ(c.ci.level, o.level);
    const double side = (r.x.hi - r.x.lo) / (o.initial << c.level);
    EXPECT_NEAR(c.x1 - c.x0, side, 1e-12);
    if (c.leaf) area += (c.x1 - c.x0) * (c.y1 - c.y0);
  }
  EXPECT_EQ(episodes, r.episodes);
  EXPECT_NEAR(area, (r.x.hi - r.x.lo) * (r.y.hi - r.y.lo), 1e-12);
}

struct BoundaryFigures {
  double worst_point{0.0};     // largest distance of a contour point from the boundary
  double worst_coverage{0.0};  // largest distance of a boundary point from the contour
  int far_cells{0};            // level-0 cells far from the boundary
  int far_wrong{0};            // of those: refined, undecided or p not 0 / 1 as expected
};

BoundaryFigures Measure(const EnvelopeResult& r, const EnvelopeOptions& o) {
  BoundaryFigures f;
  const auto lines = ContourLines(r, 0.5);
  std::vector<std::array<double, 2>> points;
  for (const auto& line : lines) points.insert(points.end(), line.begin(), line.end());
  for (const auto& p : points) {
    f.worst_point = std::max(f.worst_point, DistanceToBoundary(p[0], p[1]));
  }
  for (int k = 0; k <= 200; ++k) {
    const double x = k / 200.0;
    double best = INFINITY;
    for (const auto& p : points) best = std::min(best, std::hypot(p[0] - x, p[1] - Boundary(x)));
    f.worst_coverage = std::max(f.worst_coverage, best);
  }
  // far: more than half a level-0 side from the boundary
  const double s = 0.5 / o.initial;
  for (const EnvelopeCell& c : r.cells) {
    if (c.level != 0) continue;
    double d = INFINITY;  // distance from the rectangle to the curve
    for (int k = 0; k <= 4000; ++k) {
      const double u = k / 4000.0;
      const double dx = std::max({c.x0 - u, 0.0, u - c.x1});
      const double dy = std::max({c.y0 - Boundary(u), 0.0, Boundary(u) - c.y1});
      d = std::min(d, std::hypot(dx, dy));
    }
    if (d <= s) continue;
    ++f.far_cells;
    const bool above = c.y0 > Boundary(0.5 * (c.x0 + c.x1));
    const bool ok = c.leaf && !EnvelopeUndecided(c, o.p_low, o.p_high) &&
                    c.p == (above ? 1.0 : 0.0);
    if (!ok) ++f.far_wrong;
  }
  return f;
}

// the default options (4 x 4, 3 levels: a 32 x 32 finest grid) trace the boundary of
// `evaluate` to within one finest cell's diagonal and decide the cells far from it
EnvelopeResult ExpectTracedWithinOneFinestCell(const char* name,
                                               const EnvelopeEvaluator& evaluate) {
  const EnvelopeOptions o;
  const EnvelopeResult r = MapEnvelope(Unit(), Unit(), o, evaluate);
  ExpectConsistent(r, o);
  const double diagonal = std::sqrt(2.0) / 32.0;
  const BoundaryFigures f = Measure(r, o);
  std::printf("%s: %lld episodes in %d rounds, %zu cells; contour %.4f, "
              "coverage %.4f (diagonal %.4f); far cells %d\n",
              name, static_cast<long long>(r.episodes), r.rounds, r.cells.size(),
              f.worst_point, f.worst_coverage, diagonal, f.far_cells);
  EXPECT_LT(f.worst_point, diagonal);
  EXPECT_LT(f.worst_coverage, diagonal);
  EXPECT_GE(f.far_cells, 6);
  EXPECT_EQ(f.far_wrong, 0);
  return r;
}

TEST(EnvelopeTest, DeterministicBoundaryIsTracedWithinOneFinestCell) {
  const EnvelopeResult r = ExpectTracedWithinOneFinestCell("deterministic", Deterministic);
  EXPECT_EQ(ContourLines(r, 0.5).size(), 1u);  // one line, from x = 0 to x = 1
  EXPECT_LT(r.episodes, 32 * 32 * 8 / 3);       // a uniform 32 x 32 grid: 8192
  EXPECT_EQ(r.stop_reason.rfind("done", 0), 0u) << r.stop_reason;
}

TEST(EnvelopeTest, StochasticBoundaryIsTracedWithinOneFinestCell) {
  const EnvelopeResult r = ExpectTracedWithinOneFinestCell("stochastic", Stochastic);
  // the same rules on the uniform 32 x 32 grid from the start (8 episodes each, extra ones
  // where undecided): the adaptive map spends its episodes near the boundary only
  EnvelopeOptions uniform;
  uniform.initial = 32;
  uniform.max_level = 0;
  const EnvelopeResult u = MapEnvelope(Unit(), Unit(), uniform, Stochastic);
  std::printf("stochastic: uniform 32 x 32 grid with the same rules: %lld episodes\n",
              static_cast<long long>(u.episodes));
  EXPECT_LT(r.episodes, 0.6 * 32 * 32 * 8);
  EXPECT_LT(r.episodes, 0.5 * static_cast<double>(u.episodes));
  EXPECT_EQ(r.stop_reason.rfind("done", 0), 0u) << r.stop_reason;
}

// fail iff x > 0.5: the boundary lies on the sides of the 2 x 2 grid; every cell has it
// beside it, so all four are split once and then decided: 4 * 8 + 16 * 8 episodes
TEST(EnvelopeTest, StraightBoundaryOnCellSides) {
  EnvelopeOptions o;
  o.initial = 2;
  o.max_level = 1;
  const EnvelopeResult r = MapEnvelope(Unit(), Unit(), o, RightHalfFails);
  ExpectConsistent(r, o);
  EXPECT_EQ(r.rounds, 2);
  EXPECT_EQ(r.episodes, 4 * 8 + 16 * 8);
  ASSERT_EQ(r.cells.size(), 20u);
  // order: the 2 x 2 grid row-major, then the children of cell 0, 1, 2, 3, each row-major
  EXPECT_EQ(r.cells[1].x0, 0.5);
  EXPECT_EQ(r.cells[2].y0, 0.5);
  EXPECT_EQ(r.cells[4 + 4 + 1].x0, 0.75);  // cell 1's second child
  EXPECT_EQ(r.cells[4 + 4 + 2].y0, 0.25);  // cell 1's third child
  for (std::size_t k = 4; k < 20; ++k) EXPECT_EQ(r.cells[k].round, 1);
  const auto lines = ContourLines(r, 0.5);
  ASSERT_EQ(lines.size(), 1u);
  // the finest-grid crossings lie on x = 0.5, from the border y = 0 to y = 1
  for (const auto& p : lines[0]) EXPECT_DOUBLE_EQ(p[0], 0.5);
  EXPECT_DOUBLE_EQ(std::min(lines[0].front()[1], lines[0].back()[1]), 0.0);
  EXPECT_DOUBLE_EQ(std::max(lines[0].front()[1], lines[0].back()[1]), 1.0);
  EXPECT_EQ(lines[0].size(), 6u);  // the border points and the 4 finest centres' rows
}

// every episode fails with probability 1/2 (odd episodes fail): nothing is ever decided,
// so every cell reaches max_level and then gets extra episodes up to max_cell_episodes
TEST(EnvelopeTest, UndecidedCellsGetExtraEpisodesUpToTheCap) {
  EnvelopeOptions o;
  o.initial = 2;
  o.max_level = 1;
  std::vector<std::int64_t> next(64, 0);  // the next episode index expected per cell
  int expected_round = 0;
  const EnvelopeResult r = MapEnvelope(
      Unit(), Unit(), o, [&](const std::vector<EnvelopeQuery>& qs, int round) {
        EXPECT_EQ(round, expected_round++);
        std::vector<bool> out;
        for (const EnvelopeQuery& q : qs) {
          EXPECT_LT(q.cell, next.size());
          EXPECT_EQ(q.episode, next[q.cell]++);
          out.push_back(q.episode % 2 == 1);
        }
        return out;
      });
  ExpectConsistent(r, o);
  // round 0: 4 x 8; round 1: 16 x 8; rounds 2, 3, 4: 16 x 8 more each (8 -> 32)
  EXPECT_EQ(r.rounds, 5);
  EXPECT_EQ(r.episodes, 4 * 8 + 16 * 32);
  for (const EnvelopeCell& c : r.cells) {
    EXPECT_EQ(c.p, 0.5);
    if (c.leaf) {
      EXPECT_EQ(c.trials, 32);
      const Interval w = WilsonInterval(16, 32, 0.95);
      EXPECT_EQ(c.ci.lo, w.lo);
      EXPECT_NEAR(c.ci.lo, 0.3363, 1e-4);  // (17.92 - 1.96 sqrt(8.96)) / 35.84
    }
  }
  // p = 0.5 everywhere: no 0.75 line crosses the map
  EXPECT_TRUE(ContourLines(r, 0.75).empty());
}

// a checkerboard of p 0 / 1 on a 2 x 2 grid: the centre square of the contour grid is a
// saddle (mean 0.5 >= 0.5, so the failing cells join through it); the two lines cut off
// the safe corners, from border to border through the crossings of the finest centres
TEST(EnvelopeTest, ContourResolvesASaddle) {
  EnvelopeOptions o;
  o.initial = 2;
  o.max_level = 0;
  const EnvelopeResult r = MapEnvelope(
      Unit(), Unit(), o, [](const std::vector<EnvelopeQuery>& qs, int) {
        std::vector<bool> out;
        for (const EnvelopeQuery& q : qs) out.push_back((q.x > 0.5) != (q.y > 0.5));
        return out;
      });
  EXPECT_EQ(r.rounds, 1);
  const auto lines = ContourLines(r, 0.5);
  ASSERT_EQ(lines.size(), 2u);
  using Line = std::vector<std::array<double, 2>>;
  const Line a = {{0.0, 0.5}, {0.25, 0.5}, {0.5, 0.25}, {0.5, 0.0}};
  const Line b = {{0.5, 1.0}, {0.5, 0.75}, {0.75, 0.5}, {1.0, 0.5}};
  const auto same = [](Line l, const Line& want) {
    if (l.front() != want.front()) std::reverse(l.begin(), l.end());
    return l == want;
  };
  EXPECT_TRUE(same(lines[0], a) || same(lines[0], b));
  EXPECT_TRUE(same(lines[1], a) || same(lines[1], b));
  EXPECT_FALSE(same(lines[0], a) && same(lines[1], a));
}

TEST(EnvelopeTest, QueriesAreCellCentresAndEpisodesContinue) {
  EnvelopeOptions o;
  o.initial = 3;
  o.max_level = 2;
  std::vector<EnvelopeQuery> seen;
  const EnvelopeResult r = MapEnvelope(
      EnvelopeRange{2.0, 5.0}, EnvelopeRange{-1.0, 1.0}, o,
      [&](const std::vector<EnvelopeQuery>& qs, int round) {
        seen.insert(seen.end(), qs.begin(), qs.end());
        return Stochastic(qs, round);
      });
  ExpectConsistent(r, o);
  std::vector<std::int64_t> next(r.cells.size(), 0);
  for (const EnvelopeQuery& q : seen) {
    const EnvelopeCell& c = r.cells[q.cell];
    EXPECT_EQ(q.x, 0.5 * (c.x0 + c.x1));
    EXPECT_EQ(q.y, 0.5 * (c.y0 + c.y1));
    EXPECT_EQ(q.episode, next[q.cell]++);
  }
  for (std::size_t k = 0; k < r.cells.size(); ++k) EXPECT_EQ(next[k], r.cells[k].trials);
  EXPECT_EQ(static_cast<std::int64_t>(seen.size()), r.episodes);
}

TEST(EnvelopeTest, SameInputsGiveTheSameResult) {
  const EnvelopeOptions o;
  ExpectSame(MapEnvelope(Unit(), Unit(), o, Stochastic),
             MapEnvelope(Unit(), Unit(), o, Stochastic));
  const EnvelopeResult r = MapEnvelope(Unit(), Unit(), o, Stochastic);
  const auto a = ContourLines(r, 0.5);
  const auto b = ContourLines(r, 0.5);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]);
}

TEST(EnvelopeTest, BudgetIsRespected) {
  EnvelopeOptions o;
  const EnvelopeResult full = MapEnvelope(Unit(), Unit(), o, Stochastic);
  for (const std::int64_t budget : {128, 300, 777, 1000}) {
    o.budget = budget;
    const EnvelopeResult r = MapEnvelope(Unit(), Unit(), o, Stochastic);
    ExpectConsistent(r, o);
    EXPECT_LE(r.episodes, budget);
    EXPECT_GT(r.episodes, budget - 4 * o.episodes);  // only whole actions are left out
    EXPECT_EQ(r.stop_reason.rfind("budget", 0), 0u) << r.stop_reason;
    // the cells flown are those of the unlimited run, in the same order
    ASSERT_LE(r.cells.size(), full.cells.size());
    for (std::size_t k = 0; k < r.cells.size(); ++k) {
      EXPECT_EQ(r.cells[k].x0, full.cells[k].x0);
      EXPECT_EQ(r.cells[k].y0, full.cells[k].y0);
      EXPECT_EQ(r.cells[k].level, full.cells[k].level);
    }
  }
  o.budget = full.episodes;  // exactly enough: the same map
  const EnvelopeResult same = MapEnvelope(Unit(), Unit(), o, Stochastic);
  EXPECT_EQ(same.episodes, full.episodes);
  EXPECT_EQ(same.cells.size(), full.cells.size());
}

TEST(EnvelopeTest, BadOptionsThrowNamingTheField) {
  const auto expect_throw = [](EnvelopeRange x, EnvelopeRange y, const EnvelopeOptions& o,
                               const std::string& field) {
    try {
      MapEnvelope(x, y, o, Deterministic);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const auto bad = [&](auto change, const std::string& field) {
    EnvelopeOptions o;
    change(o);
    expect_throw(Unit(), Unit(), o, field);
  };
  bad([](EnvelopeOptions& o) { o.initial = 1; }, "initial");
  bad([](EnvelopeOptions& o) { o.max_level = -1; }, "max_level");
  bad([](EnvelopeOptions& o) { o.max_level = 9; }, "max_level");  // 4 * 512 > 1024
  bad([](EnvelopeOptions& o) { o.episodes = 0; }, "episodes");
  bad([](EnvelopeOptions& o) { o.extra_episodes = -1; }, "extra_episodes");
  bad([](EnvelopeOptions& o) { o.max_cell_episodes = 7; }, "max_cell_episodes");
  bad([](EnvelopeOptions& o) { o.p_low = 0.0; }, "p_low");
  bad([](EnvelopeOptions& o) { o.p_high = 1.0; }, "p_high");
  bad([](EnvelopeOptions& o) { o.p_low = 0.7; }, "p_low");  // above p_high
  bad([](EnvelopeOptions& o) { o.p_high = std::nan(""); }, "p_high");
  bad([](EnvelopeOptions& o) { o.budget = -1; }, "budget");
  bad([](EnvelopeOptions& o) { o.budget = 127; }, "budget");  // round 0 needs 128
  bad([](EnvelopeOptions& o) { o.level = 1.0; }, "level");
  expect_throw(EnvelopeRange{1.0, 1.0}, Unit(), EnvelopeOptions{}, "x");
  expect_throw(Unit(), EnvelopeRange{0.0, INFINITY}, EnvelopeOptions{}, "y");
  EXPECT_THROW(MapEnvelope(Unit(), Unit(), EnvelopeOptions{}, EnvelopeEvaluator{}),
               std::invalid_argument);
  EXPECT_THROW(MapEnvelope(Unit(), Unit(), EnvelopeOptions{},
                           [](const std::vector<EnvelopeQuery>&, int) {
                             return std::vector<bool>(3, false);
                           }),
               std::runtime_error);
}

TEST(EnvelopeTest, MapIsDrawnWithItsScriptBeside) {
  EnvelopeOptions o;
  o.initial = 2;
  o.max_level = 1;
  const EnvelopeResult r = MapEnvelope(Unit(), Unit(), o, RightHalfFails);
  const std::string dir = ::testing::TempDir() + "/envelope_map_test";
  std::filesystem::create_directories(dir);
  const std::string png = dir + "/map.png";
  std::filesystem::remove(png);
  const EnvelopeMapSpec spec{"envelope_test", "x [m]", "y [m/s]", "fail iff x > 0.5"};
  const bool drawn = WriteEnvelopeMap(r, spec, png);
  ASSERT_EQ(drawn, GnuplotAvailable());
  if (!drawn) GTEST_SKIP() << "gnuplot is not installed";
  std::ifstream in(png, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::ifstream gp_in(dir + "/map.gp");
  const std::string gp((std::istreambuf_iterator<char>(gp_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(gp.find("set cblabel 'failure probability'"), std::string::npos);
  EXPECT_NE(gp.find("50 % contour"), std::string::npos);
  EXPECT_NE(gp.find("envelope\\_test"), std::string::npos);  // enhanced text escaped
  // the 16 leaves of the 4 x 4 finest grid, each "x y dx dy p", and the 6 contour points
  const std::string leaves = gp.substr(gp.find("$leaves << EOD\n") + 15);
  EXPECT_EQ(leaves.find("0.125 0.125 0.125 0.125 0\n"), 0u);
  const std::string block = leaves.substr(0, leaves.find("EOD\n"));
  EXPECT_EQ(std::count(block.begin(), block.end(), '\n'), 16);
  const std::string contour = gp.substr(gp.find("$contour << EOD\n") + 16);
  EXPECT_EQ(contour.find("0.5 0\n0.5 0.125\n"), 0u);
}

}  // namespace
}  // namespace deltabench::bench
