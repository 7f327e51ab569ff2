// reproduce's attribution table for experiment 1: on the same episodes, px4 ->
// reference_outer -> + NDOB -> + HPF -> each extra, every step's change the difference of
// the two rows' means (as printed, to their three significant digits); the open readings'
// rows in the tables; the paired table recomputed from the cells' episodes (improvement, its
// interval's width, the exact Wilcoxon p); the budget's arithmetic on a tiny run; a
// randomisation applied to every cell on common random numbers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench/montecarlo/episode_table.h"
#include "bench/studies/sweep.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

using test::Cli;
using test::CliResult;

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  std::getline(s, cell, '|');  // before the first bar
  while (std::getline(s, cell, '|')) {
    const auto a = cell.find_first_not_of(' ');
    const auto b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

TEST(ReproduceCliTest, AttributionStepsArePairedWithTheRowAbove) {
  const auto dir = test::FreshDir("reproduce_cli", "attribution");
  const CliResult r = Cli({"reproduce", "--only", "1", "--episodes", "2", "--jobs", "1", "--set",
                           "episode.duration=3", "--quiet", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::size_t at = r.out.find("Attribution (base position RMSE [mm])");
  ASSERT_NE(at, std::string::npos) << r.out;
  std::stringstream table(r.out.substr(at));
  std::string line;
  const std::vector<std::string> order = {
      "px4",          "reference_outer", "ndob", "ndob_hpf", "ndob_hpf_plus, torque ff only",
      "ndob_hpf_plus"};
  int rows = 0;
  double before = 0.0;
  while (std::getline(table, line)) {
    if (line.rfind("| ", 0) != 0 || line.find("---") != std::string::npos) {
      if (rows > 0 && line.empty()) break;
      continue;
    }
    const std::vector<std::string> c = Cells(line);
    if (c.size() != 7 || c[1] == "row") continue;
    const std::size_t k = static_cast<std::size_t>(rows % 6);
    EXPECT_EQ(c[1], order[k]) << line;
    const double mean = std::strtod(c[3].c_str(), nullptr);
    if (k == 0) {
      EXPECT_TRUE(c[4].empty()) << line;
    } else {
      const double change = std::strtod(c[4].c_str(), nullptr);
      // three significant digits on each printed value
      EXPECT_NEAR(change, mean - before, 6e-3 * (std::abs(mean) + std::abs(before)) + 1e-3) << line;
    }
    before = mean;
    ++rows;
  }
  EXPECT_EQ(rows, 3 * 6);
}

TEST(ReproduceCliTest, OpenReadingsHaveRowsOfTheirOwn) {
  const auto dir = test::FreshDir("reproduce_cli", "readings");
  const CliResult r = Cli({"reproduce", "--only", "1,3", "--episodes", "1", "--jobs", "1", "--set",
                           "episode.duration=2.5", "--quiet", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* row : {"| ndob, commanded attitude ", "| ndob_hpf, commanded attitude ",
                          "| px4, inertia torque scale ", "| ndob_hpf, inertia torque scale ",
                          "| px4, planned compensation ", "| eso, planned compensation ",
                          "| ndob_hpf, planned compensation "}) {
    EXPECT_NE(r.out.find(row), std::string::npos) << row;
  }
  // the commanded reading's own attribution chain, three steps per case
  const std::size_t at = r.out.find("Attribution, the NDOB's attitude read as the commanded one");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string rest = r.out.substr(at, r.out.find("\n\n", r.out.find("| ---", at)) - at);
  std::size_t steps = 0;
  std::istringstream table(rest);
  for (std::string line; std::getline(table, line);) {
    const std::vector<std::string> c = Cells(line);
    if (c.size() > 1 && c[1].size() > 18 &&
        c[1].compare(c[1].size() - 18, 18, "commanded attitude") == 0) {
      ++steps;
    }
  }
  EXPECT_EQ(steps, 3u * 2u) << rest;  // ndob and ndob_hpf rows, three cases
  EXPECT_NE(
      r.out.find("ndob, commanded attitude = ndob with reference_method.ndob_attitude=commanded"),
      std::string::npos);
  EXPECT_NE(r.out.find("px4, planned compensation = px4 with arm_control.compensation=planned"),
            std::string::npos);
}

// The budget on a tiny run: for every flown mechanism of every controller, change = without
// - full and share = 1 - without/full, to the printed digits; the flights printed first are
// the episodes that fly.
TEST(ReproduceCliTest, BudgetArithmeticHolds) {
  const auto dir = test::FreshDir("reproduce_cli", "budget");
  const CliResult r = Cli({"reproduce", "--only", "1", "--budget", "--episodes", "2", "--jobs", "1",
                           "--set", "episode.duration=2.5", "--quiet", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  // experiment 1: 10 rows x 3 cases x 2 episodes; budget: 5 controllers x (full + 9 flown
  // mechanisms; wind is absent from the scenario) x 2, and the Sobol designs 2 x (factors + 3)
  // (px4, reference_outer: 7 factors; ndob, ndob_hpf, ndob_hpf_plus: 8)
  const int flights = 10 * 3 * 2 + 5 * 10 * 2 + 2 * (10 + 10 + 11 + 11 + 11);
  EXPECT_NE(r.out.find("reproduce: " + std::to_string(flights) + " flights"), std::string::npos)
      << r.out.substr(0, 200);
  std::ifstream md(dir / "budget.md");
  ASSERT_TRUE(md.good());
  std::string line;
  int checked = 0;
  int tables = 0;
  double full = 0.0;
  while (std::getline(md, line)) {
    const std::vector<std::string> c = Cells(line);
    if (c.size() != 5 || c[0] == "mechanism" || c[0].find("---") != std::string::npos) continue;
    if (c[0] == "(full model)") {
      full = std::strtod(c[2].c_str(), nullptr);
      ++tables;
      continue;
    }
    if (c[3].empty()) {  // not flown: absent from the scenario
      EXPECT_NE(c[2].find("not flown"), std::string::npos) << line;
      continue;
    }
    const double without = std::strtod(c[2].c_str(), nullptr);
    const double change = std::strtod(c[3].c_str(), nullptr);
    const double share = std::strtod(c[4].c_str(), nullptr);
    EXPECT_NEAR(change, without - full, 6e-3 * (std::abs(without) + std::abs(full)) + 1e-3) << line;
    EXPECT_NEAR(share, 100.0 * (1.0 - without / full), 0.6 * (1.0 + std::abs(without / full)) + 0.1)
        << line;
    ++checked;
  }
  EXPECT_EQ(tables, 5);
  EXPECT_EQ(checked, 5 * 9);
  for (const char* removal : {"servo.model=ideal", "servo.backlash=0", "bus.timing=instant",
                              "servo.command_quantum=0", "calibration.servo_zero=0,0,0"}) {
    EXPECT_NE(r.out.find(removal), std::string::npos) << removal;
  }
  EXPECT_NE(r.out.find("Sobol indices, ndob_hpf"), std::string::npos);
  EXPECT_TRUE(std::ifstream(dir / "budget" / "sobol_exp1_ndob_hpf" / "sensitivity.md").good());
}

// The exact two-sided p of Wilcoxon's signed-rank test, from its definition: under H0 each
// of the n ranks carries a + or a - with probability 1/2, independently, so W+ takes each
// of the 2^n sign patterns' rank sums with probability 2^-n; p = min(1, 2 min(P(W+ <= w),
// P(W+ >= w))). Counted over the patterns (n <= 20), not by the bench's recursion.
double ExactSignedRankP(const std::vector<double>& d) {
  std::vector<double> magnitude;
  for (const double x : d) magnitude.push_back(std::abs(x));
  std::vector<double> sorted = magnitude;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = d.size();
  double w = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double rank = static_cast<double>(
        std::lower_bound(sorted.begin(), sorted.end(), magnitude[i]) - sorted.begin() + 1);
    if (d[i] > 0.0) w += rank;
  }
  std::uint64_t le = 0;
  std::uint64_t ge = 0;
  const std::uint64_t patterns = std::uint64_t{1} << n;
  for (std::uint64_t m = 0; m < patterns; ++m) {
    double sum = 0.0;
    for (std::size_t r = 0; r < n; ++r) {
      if ((m >> r) & 1U) sum += static_cast<double>(r + 1);
    }
    le += sum <= w ? 1 : 0;
    ge += sum >= w ? 1 : 0;
  }
  return std::min(1.0, 2.0 * static_cast<double>(std::min(le, ge)) / static_cast<double>(patterns));
}

// reproduce's paired table recomputed from the cells' episodes.csv: every row pairs the
// candidate's episode i with the baseline's episode i (the same index and seed), and
//   - improvement = 1 - mean(b)/mean(a), to its three printed digits;
//   - Wilcoxon p = the exact signed-rank p of d_i = a_i - b_i (8 untied pairs), to its two
//     printed digits: a pairing of other rows changes it (the means would not);
//   - the 95 % paired-bootstrap CI has the width the pairing gives. To first order a
//     replicate of the ratio mean(b*)/mean(a*) is r + mean(u*)/mean(a), u_i = b_i - r a_i,
//     so the bootstrap's sd is sd_n(u) / (sqrt(n) mean(a)) (sd_n: divisor n) and the 95 %
//     half-width 1.96 times that; the BCa's corrections for bias and skew are of relative
//     order n^-1/2, and the test accepts 0.7 to 1.4 times the first-order width (measured
//     0.96 to 1.19). Resampling a and b apart would give the unpaired width,
//     sqrt(var b + r^2 var a) / (sqrt(n) mean(a)): 1.5 to 27 times wider on these rows,
//     and the rows where it is more than twice as wide must fail then.
TEST(ReproduceCliTest, PairedTableRecomputesFromTheEpisodes) {
  const auto dir = test::FreshDir("reproduce_cli", "paired");
  const CliResult r = Cli({"reproduce", "--only", "3", "--episodes", "8", "--jobs", "2", "--set",
                           "episode.duration=2.5", "--quiet", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream md(dir / "reproduce.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("Paired on the same episodes");
  ASSERT_NE(at, std::string::npos);
  std::map<std::string, std::string> metric_of;  // label -> metric name
  for (const std::string& m : MetricNames()) metric_of[DisplayOf(m).label] = m;
  const auto cell_dir = [](const std::string& label) {
    std::string name;
    for (std::size_t i = 0; i < label.size(); ++i) {
      if (label.compare(i, 2, ", ") == 0) {
        name += "__";
        ++i;
      } else {
        name += label[i] == ' ' ? '_' : label[i];
      }
    }
    return name;
  };
  std::vector<std::string> cases;
  std::istringstream table(text.substr(at));
  int checked = 0;
  int discriminating = 0;
  for (std::string line; std::getline(table, line);) {
    if (checked > 0 && line.empty()) break;
    const std::vector<std::string> c = Cells(line);
    if (c.size() != 5 || c[0] == "case" || c[0].find("---") != std::string::npos) continue;
    if (std::find(cases.begin(), cases.end(), c[0]) == cases.end()) cases.push_back(c[0]);
    const std::size_t k = std::find(cases.begin(), cases.end(), c[0]) - cases.begin() + 1;
    const std::size_t vs = c[1].find(" vs ");
    ASSERT_NE(vs, std::string::npos) << line;
    const std::string cells =
        (dir / "exp3_ee_stabilisation" / "cells").string() + "/case" + std::to_string(k) + "_";
    const EpisodeTable base =
        ReadEpisodeTable(cells + cell_dir(c[1].substr(vs + 4)) + "/episodes.csv");
    const EpisodeTable cand =
        ReadEpisodeTable(cells + cell_dir(c[1].substr(0, vs)) + "/episodes.csv");
    ASSERT_EQ(base.index, cand.index) << line;
    ASSERT_EQ(base.seed, cand.seed) << line;
    ASSERT_EQ(metric_of.count(c[2]), 1u) << line;
    const std::vector<double> a = base.OkValues(metric_of[c[2]]);
    const std::vector<double> b = cand.OkValues(metric_of[c[2]]);
    ASSERT_EQ(a.size(), 8u);
    double sa = 0.0;
    double sb = 0.0;
    std::vector<double> d;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(std::isfinite(a[i]) && std::isfinite(b[i])) << line;
      sa += a[i];
      sb += b[i];
      d.push_back(a[i] - b[i]);
    }
    const double n = static_cast<double>(a.size());
    const double ratio = sb / sa;
    double su = 0.0;
    double sva = 0.0;
    double svb = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      su += std::pow(b[i] - ratio * a[i], 2);
      sva += std::pow(a[i] - sa / n, 2);
      svb += std::pow(b[i] - sb / n, 2);
    }
    const double paired = 100.0 * 1.96 * std::sqrt(su / n) / (std::sqrt(n) * sa / n);
    const double unpaired =
        100.0 * 1.96 * std::sqrt((svb + ratio * ratio * sva) / n) / (std::sqrt(n) * sa / n);
    // "x [lo, hi]" in percent
    double improvement = 0.0;
    double lo = 0.0;
    double hi = 0.0;
    ASSERT_EQ(std::sscanf(c[3].c_str(), "%lf [%lf, %lf]", &improvement, &lo, &hi), 3) << line;
    const double expected = 100.0 * (1.0 - ratio);
    EXPECT_NEAR(improvement, expected, 6e-3 * std::abs(expected) + 1e-3) << line;
    EXPECT_LE(lo, improvement) << line;
    EXPECT_GE(hi, improvement) << line;
    const double half = 0.5 * (hi - lo);
    EXPECT_GT(half, 0.7 * paired) << line << " (paired first-order half-width " << paired << ")";
    EXPECT_LT(half, 1.4 * paired) << line << " (paired first-order half-width " << paired << ")";
    discriminating += unpaired > 2.0 * paired ? 1 : 0;
    const double p = ExactSignedRankP(d);
    EXPECT_NEAR(std::strtod(c[4].c_str(), nullptr), p, 0.051 * p) << line;
    ++checked;
  }
  EXPECT_EQ(checked, 4 * 5 * 2);  // 4 cases x 5 candidates x 2 metrics
  EXPECT_GE(discriminating, 10) << "rows whose pairing narrows the interval more than twice";
}

// A randomisation flies in every cell with the same draws (common random numbers).
TEST(ReproduceCliTest, RandomisationAppliesToEveryCell) {
  const auto dir = test::FreshDir("reproduce_cli", "randomize");
  const CliResult r = Cli({"reproduce", "--only", "3", "--episodes", "2", "--jobs", "1", "--set",
                           "episode.duration=2.5", "--randomize", "quad.mass=uniform(1.3,1.45)",
                           "--quiet", "--out", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream md(dir / "reproduce.md");
  std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  // after the as-built tolerances every cell draws (calibration.*)
  const std::size_t drawn = text.find("Every cell draws per episode (common random numbers): ");
  ASSERT_NE(drawn, std::string::npos);
  const std::string line = text.substr(drawn, text.find('\n', drawn) - drawn);
  EXPECT_NE(line.find("calibration.servo_zero=uniform("), std::string::npos) << line;
  EXPECT_NE(line.find("quad.mass=uniform(1.3,1.45)"), std::string::npos) << line;
  // the drawn column of two cells' episode tables: the same values, each in range
  auto draws = [&](const std::string& cell) {
    std::ifstream csv(dir / "exp3_ee_stabilisation" / "cells" / cell / "episodes.csv");
    // commas outside quotes (a drawn vector is one quoted x,y,z field) become cell bars
    const auto bars = [](std::string fields) {
      bool quoted = false;
      for (char& ch : fields) {
        if (ch == '"') quoted = !quoted;
        if (ch == ',' && !quoted) ch = '|';
      }
      return "|" + fields;
    };
    std::string header;
    std::getline(csv, header);
    const std::vector<std::string> names = Cells(bars(header));
    const auto col = std::find(names.begin(), names.end(), "quad.mass") - names.begin();
    std::vector<std::string> values;
    std::string row;
    while (std::getline(csv, row)) {
      const std::vector<std::string> c = Cells(bars(row));
      if (static_cast<std::size_t>(col) < c.size())
        values.push_back(c[static_cast<std::size_t>(col)]);
    }
    return values;
  };
  const std::vector<std::string> a = draws("case1_px4");
  const std::vector<std::string> b = draws("case4_ndob_hpf__planned_compensation");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a[0], a[1]);
  for (const std::string& v : a) {
    EXPECT_GE(std::strtod(v.c_str(), nullptr), 1.3);
    EXPECT_LT(std::strtod(v.c_str(), nullptr), 1.45);
  }
}

}  // namespace
}  // namespace deltabench::bench
