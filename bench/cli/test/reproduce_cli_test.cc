// reproduce's attribution table for experiment 1: on the same episodes, px4 ->
// reference_outer -> + NDOB -> + HPF -> each extra, every step's change the difference of
// the two rows' means (as printed, to their three significant digits).

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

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
  const std::vector<std::string> order = {"px4",      "reference_outer",
                                          "ndob",     "ndob_hpf",
                                          "ndob_hpf_plus, torque ff only", "ndob_hpf_plus"};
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
      EXPECT_NEAR(change, mean - before, 6e-3 * (std::abs(mean) + std::abs(before)) + 1e-3)
          << line;
    }
    before = mean;
    ++rows;
  }
  EXPECT_EQ(rows, 3 * 6);
}

}  // namespace
}  // namespace deltabench::bench
