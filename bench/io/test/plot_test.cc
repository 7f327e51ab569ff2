// Plots: the gnuplot script is written next to the PNG (it redraws the PNG by hand), the PNG
// takes its name only once drawn, a failing gnuplot is reported with what it said, and
// without gnuplot nothing is written.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "bench/io/atomic_file.h"
#include "bench/io/plot.h"
#include "tests/test_files.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Slurp;

fs::path Dir(const std::string& name) { return test::EmptyDir("plot_test", name); }

PlotSpec TwoPoints() {
  PlotSpec spec;
  spec.title = "base RMSE over payload mass";
  spec.x_label = "payload mass [kg]";
  spec.y_label = "base RMSE [mm]";
  spec.note = "mean, 95 % CI, N = 2";
  spec.series = {{"px4", {0.0, 0.5}, {1.0, 2.0}, {0.9, 1.8}, {1.1, 2.2}, {}}};
  return spec;
}

// PATH set to one directory for the life of the object (and restored after)
class PathOnly {
 public:
  explicit PathOnly(const fs::path& dir) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv("PATH", dir.c_str(), 1);
  }
  ~PathOnly() {
    if (had_) {
      ::setenv("PATH", old_.c_str(), 1);
    } else {
      ::unsetenv("PATH");
    }
  }
  PathOnly(const PathOnly&) = delete;
  PathOnly& operator=(const PathOnly&) = delete;

 private:
  bool had_{false};
  std::string old_;
};

// an executable `gnuplot` in `dir` that runs `body` (a shell script)
void FakeGnuplot(const fs::path& dir, const std::string& body) {
  fs::create_directories(dir);
  const fs::path p = dir / "gnuplot";
  std::ofstream(p) << "#!/bin/sh\n" << body;
  ::chmod(p.c_str(), 0755);
}

TEST(PlotTest, ScriptIsWrittenNextToThePng) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path d = Dir("real");
  const std::string png = (d / "sweep_base_rmse.png").string();
  EXPECT_EQ(GnuplotScriptPath(png), (d / "sweep_base_rmse.gp").string());
  ASSERT_TRUE(WritePlot(TwoPoints(), png));
  EXPECT_EQ(Slurp(png).substr(0, 8), "\x89PNG\r\n\x1a\n");
  const std::string script = Slurp(d / "sweep_base_rmse.gp");
  // the saved script draws the PNG itself (not the temporary it was drawn through)
  EXPECT_NE(script.find("set output '" + png + "'\n"), std::string::npos) << script;
  EXPECT_NE(script.find("redraw with: gnuplot " + (d / "sweep_base_rmse.gp").string()),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("title 'px4' noenhanced"), std::string::npos) << script;
  for (const char* left :
       {"sweep_base_rmse.png.partial", "sweep_base_rmse.gp.partial", "sweep_base_rmse.gp.log"}) {
    EXPECT_FALSE(fs::exists(d / left)) << left;
  }
}

TEST(PlotTest, FailingGnuplotIsReportedWithWhatItSaid) {
  const fs::path d = Dir("failing");
  FakeGnuplot(d / "bin", "echo \"line 7: undefined variable: nonsense\" >&2\nexit 1\n");
  const PathOnly path(d / "bin");
  ASSERT_TRUE(GnuplotAvailable());
  EXPECT_EQ(GnuplotExecutable(), (d / "bin" / "gnuplot").string());
  const std::string png = (d / "plot.png").string();
  try {
    (void)WritePlot(TwoPoints(), png);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "gnuplot failed on " + (d / "plot.gp").string() +
                                         ": line 7: undefined variable: nonsense\n");
  }
  EXPECT_FALSE(fs::exists(png));
  EXPECT_FALSE(fs::exists(png + kTemporarySuffix));
  EXPECT_TRUE(fs::exists(d / "plot.gp"));  // the script stays, to be mended and redrawn
}

TEST(PlotTest, WithoutGnuplotNothingIsWritten) {
  const fs::path d = Dir("missing");
  fs::create_directories(d / "empty_bin");
  const PathOnly path(d / "empty_bin");
  EXPECT_FALSE(GnuplotAvailable());
  EXPECT_FALSE(WritePlot(TwoPoints(), (d / "plot.png").string()));
  BarChartSpec bars;
  bars.categories = {"wind.speed", "noise"};
  bars.series = {{"first order", {0.5, 0.1}, {0.4, 0.0}, {0.6, 0.2}}};
  EXPECT_FALSE(WriteBarChart(bars, (d / "bars.png").string()));
  EXPECT_FALSE(fs::exists(d / "plot.png"));
  EXPECT_FALSE(fs::exists(d / "plot.gp"));
  EXPECT_FALSE(fs::exists(d / "bars.gp"));
}

TEST(PlotTest, BarChartChecksItsSeries) {
  BarChartSpec bars;
  EXPECT_THROW((void)WriteBarChart(bars, "unused.png"), std::invalid_argument);
  bars.categories = {"a", "b"};
  bars.series = {{"short", {0.5}, {0.4}, {0.6}}};
  try {
    (void)WriteBarChart(bars, "unused.png");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "bar chart series 'short' needs 2 values, lo and hi");
  }
}

TEST(PlotTest, GnuplotTextIsQuotedAndNumbersReadBack) {
  EXPECT_EQ(GnuplotQuote("it's"), "'it''s'");
  EXPECT_EQ(GnuplotNumber(std::numeric_limits<double>::quiet_NaN()), "NaN");
  EXPECT_EQ(std::stod(GnuplotNumber(0.1)), 0.1);
}

}  // namespace
}  // namespace deltabench::bench
