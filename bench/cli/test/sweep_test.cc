// Sweeps: axis parsing (lists, inclusive ranges, errors), the grid, and a small sweep
// end to end (sweep.csv, paired comparisons, plot, common random numbers across cells).

#include "bench/studies/sweep.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/cli/cli.h"
#include "bench/episode/episode.h"
#include "bench/io/errors.h"
#include "control/controller_factory.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Slurp;

std::string ErrorOf(const std::string& text) {
  try {
    ParseSweepAxis(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepAxis, ParsesListsAndInclusiveRanges) {
  const SweepAxis m = ParseSweepAxis("payload.mass=0:0.1:0.4");
  EXPECT_EQ(m.key, "payload.mass");
  EXPECT_EQ(m.values, (std::vector<std::string>{"0", "0.1", "0.2", "0.3", "0.4"}));
  EXPECT_TRUE(m.numeric);
  EXPECT_EQ(ParseSweepAxis("payload.mass=0.4:-0.2:0").values,
            (std::vector<std::string>{"0.4", "0.2", "0"}));
  EXPECT_EQ(ParseSweepAxis("payload.mass=0:0.15:0.4").values,
            (std::vector<std::string>{"0", "0.15", "0.3"}));
  const SweepAxis c = ParseSweepAxis("controller=px4");
  EXPECT_EQ(c.key, "controller.name");
  EXPECT_FALSE(c.numeric);
  const SweepAxis w = ParseSweepAxis("wind.turbulence=light, moderate,severe");
  EXPECT_EQ(w.values, (std::vector<std::string>{"light", "moderate", "severe"}));
  EXPECT_EQ(ParseSweepAxis("world.initial_position.z=1,2").key, "world.initial_position.z");
}

TEST(SweepAxis, RejectsBadAxesClearly) {
  EXPECT_NE(ErrorOf("payload.mas=0,1").find("unknown key 'payload.mas'"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.mass=").find("empty value list"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.mass").find("expected key=value"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.mass=0,,1").find("empty value"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.mass=0,-1").find("value '-1' is not accepted"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.mass=0:0:1").find("empty"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.mass=1:0.1:0").find("empty"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.mass=0:1").find("a:step:b"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.mass=0:1e-6:1").find("10000"), std::string::npos);
  EXPECT_NE(ErrorOf("controller=px4,warp").find("'warp' is not accepted"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.shape=0:1:2").find("numeric key"), std::string::npos);
  EXPECT_NE(ErrorOf("payload.mass=0.1,0.1").find("twice"), std::string::npos);
}

TEST(SweepGrid, IsCartesianFirstAxisSlowest) {
  const std::vector<CellSpec> cells =
      GridCells({ParseSweepAxis("payload.mass=0,0.2"), ParseSweepAxis("wind.turbulence=light,moderate,severe")});
  ASSERT_EQ(cells.size(), 6u);
  EXPECT_EQ(cells[0].dir_name, "000_payload.mass=0_wind.turbulence=light");
  EXPECT_EQ(cells[5].dir_name, "005_payload.mass=0.2_wind.turbulence=severe");
  EXPECT_EQ(cells[4].sets, (std::vector<std::string>{"payload.mass=0.2", "wind.turbulence=moderate"}));
  EXPECT_THROW(GridCells({ParseSweepAxis("payload.mass=0"), ParseSweepAxis("payload.mass=1")}), InputError);
}

TEST(Sweep, WritesTableComparisonsAndPlotOnCommonEpisodes) {
  const std::vector<std::string> names = control::ControllerNames();
  ASSERT_FALSE(names.empty());
  const std::string controllers = names.size() > 1 ? names[0] + "," + names[1] : names[0];
  const std::string dir = ::testing::TempDir() + "/sweep_test/small";
  fs::remove_all(dir);
  std::ostringstream out;
  std::ostringstream err;
  const int rc = RunCli({"sweep", "configs/hover_arm_payload.ini", "--sweep", "payload.mass=0.1:0.2:0.3",
                         "--sweep", "controller=" + controllers, "--episodes", "3", "--jobs", "2",
                         "--set", "episode.duration=1", "--set", "episode.settle_time=0.5",
                         "--randomize", "wind.direction=uniform(0, 360)", "--set", "wind.speed=2",
                         "--quiet", "--out", dir},
                        out, err);
  ASSERT_EQ(rc, 0) << err.str();
  const std::size_t n_ctrl = names.size() > 1 ? 2 : 1;
  const std::size_t n_cells = 2 * n_ctrl;
  const std::size_t n_metrics = MetricList(EpisodeMetrics{}).size();
  const std::string csv = Slurp(dir + "/sweep.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), 1 + n_cells * n_metrics);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "cell,payload.mass,controller.name,metric,unit,count,mean,std,min,p5,p50,p95,max,"
            "ci95_lo,ci95_hi,episodes,failures,failure_rate,failure_ci95_lo,failure_ci95_hi");
  EXPECT_NE(out.str().find("base position RMSE [mm]"), std::string::npos) << out.str();
  // common random numbers: every cell has the same seeds and wind directions
  const std::vector<CellSpec> cells = GridCells(
      {ParseSweepAxis("payload.mass=0.1:0.2:0.3"), ParseSweepAxis("controller=" + controllers)});
  const EpisodeTable first = ReadEpisodeTable(dir + "/cells/" + cells[0].dir_name + "/episodes.csv");
  for (const CellSpec& c : cells) {
    const EpisodeTable t = ReadEpisodeTable(dir + "/cells/" + c.dir_name + "/episodes.csv");
    EXPECT_EQ(t.seed, first.seed);
    EXPECT_EQ(t.drawn, first.drawn);
  }
  if (n_ctrl == 2) {
    const std::string paired = Slurp(dir + "/paired.csv");
    // 2 masses x 3 shown metrics
    EXPECT_EQ(std::count(paired.begin(), paired.end(), '\n'), 1 + 2 * 3) << paired;
    EXPECT_NE(Slurp(dir + "/sweep.md").find("Wilcoxon"), std::string::npos);
  }
  if (GnuplotAvailable()) {
    const std::string png = Slurp(dir + "/base_rmse.png");
    ASSERT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
  // resuming the finished sweep runs nothing and gives the same table
  std::ostringstream out2;
  ASSERT_EQ(RunCli({"sweep", "configs/hover_arm_payload.ini", "--sweep", "payload.mass=0.1:0.2:0.3",
                    "--sweep", "controller=" + controllers, "--episodes", "3", "--jobs", "2",
                    "--set", "episode.duration=1", "--set", "episode.settle_time=0.5",
                    "--randomize", "wind.direction=uniform(0, 360)", "--set", "wind.speed=2",
                    "--quiet", "--resume", "--out", dir},
                   out2, err),
            0);
  EXPECT_EQ(Slurp(dir + "/sweep.csv"), csv);
  const std::string total = std::to_string(3 * n_cells);
  EXPECT_NE(out2.str().find(total + " episodes in " + std::to_string(n_cells) + " cells (0 run now, " +
                            total + " resumed)"),
            std::string::npos)
      << out2.str();
}

TEST(SweepCli, BadInputIsExitTwoAndWritesNothing) {
  const std::string dir = ::testing::TempDir() + "/sweep_test/bad";
  fs::remove_all(dir);
  std::ostringstream out;
  std::ostringstream err;
  const std::string cfg = "configs/hover_arm_payload.ini";
  EXPECT_EQ(RunCli({"sweep", cfg, "--sweep", "payload.mas=0,1", "--episodes", "2", "--out", dir}, out, err), 2);
  EXPECT_NE(err.str().find("unknown key"), std::string::npos);
  EXPECT_EQ(RunCli({"sweep", cfg, "--sweep", "payload.mass=", "--episodes", "2", "--out", dir}, out, err), 2);
  EXPECT_EQ(RunCli({"sweep", cfg, "--episodes", "2", "--out", dir}, out, err), 2);
  EXPECT_EQ(RunCli({"sweep", cfg, "--sweep", "payload.mass=0,1", "--episodes", "0", "--out", dir}, out, err), 2);
  EXPECT_EQ(RunCli({"sweep", cfg, "--sweep", "payload.mass=0,1", "--episodes", "2", "--metrics",
                    "base_rmse,speed", "--out", dir}, out, err), 2);
  std::ostringstream err2;
  EXPECT_EQ(RunCli({"sweep", cfg, "--sweep", "payload.mass=0,0.1", "--randomize",
                    "payload.mass=uniform(0, 0.4)", "--episodes", "2", "--out", dir}, out, err2), 2);
  EXPECT_NE(err2.str().find("also randomised"), std::string::npos) << err2.str();
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace deltabench::bench
