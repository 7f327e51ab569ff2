// `deltabench wind`: a realisation with its seed and parameters in the header; the same
// seed gives the same bytes, another seed another series; bad input exits 2.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/cli/cli.h"
#include "bench/io/errors.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Slurp;

int Cli(const std::vector<std::string>& args, std::string* err = nullptr) {
  std::ostringstream o, e;
  const int code = RunCli(args, o, e);
  if (err) *err = e.str();
  return code;
}

TEST(WindCliTest, DumpsARealisationWithSeedAndParameters) {
  const fs::path dir = fs::path(testing::TempDir()) / "deltabench_wind_cli";
  fs::remove_all(dir);
  const std::vector<std::string> base = {"wind", "configs/figure_eight_wind.ini", "--duration",
                                         "20", "--dt", "0.01"};
  auto with = [&base](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_EQ(Cli(with({"--seed", "5", "--out", (dir / "a.csv").string()})), kExitOk);
  ASSERT_EQ(Cli(with({"--seed", "5", "--out", (dir / "b.csv").string()})), kExitOk);
  ASSERT_EQ(Cli(with({"--seed", "6", "--out", (dir / "c.csv").string()})), kExitOk);
  ASSERT_EQ(Cli(with({"--seed", "5", "--follow", "--out", (dir / "f.csv").string()})), kExitOk);
  const std::string a = Slurp(dir / "a.csv");
  EXPECT_EQ(a, Slurp(dir / "b.csv"));
  EXPECT_NE(a, Slurp(dir / "c.csv"));
  EXPECT_NE(a, Slurp(dir / "f.csv"));
  EXPECT_NE(a.find("seed 5"), std::string::npos);
  EXPECT_NE(a.find("# wind.turbulence = mean_wind"), std::string::npos);
  EXPECT_NE(a.find("t_s,x_m,y_m,z_m,wind_x_mps,wind_y_mps,wind_z_mps"), std::string::npos);
  // 20 s at 0.01 s: 2000 samples, t = 0 ... 19.99 s
  std::istringstream lines(a);
  std::string line;
  int rows = 0;
  while (std::getline(lines, line)) rows += (!line.empty() && line[0] != '#' && line[0] != 't');
  EXPECT_EQ(rows, 2000);
}

TEST(WindCliTest, BadInputExitsTwo) {
  std::string err;
  EXPECT_EQ(Cli({"wind", "configs/figure_eight_wind.ini", "--duration", "10", "--dt", "0.0015",
                 "--out", "/tmp/w.csv"},
                &err),
            kExitBadInput);
  EXPECT_NE(err.find("expected a whole multiple of world.dt"), std::string::npos) << err;
  EXPECT_EQ(Cli({"wind", "configs/figure_eight_wind.ini", "--duration", "10", "--set",
                 "wind.turbulence=stormy", "--out", "/tmp/w.csv"},
                &err),
            kExitBadInput);
  EXPECT_NE(err.find("key 'wind.turbulence' value 'stormy'"), std::string::npos) << err;
}

}  // namespace
}  // namespace deltabench::bench
