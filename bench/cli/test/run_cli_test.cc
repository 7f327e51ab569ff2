// `deltabench run`: the three output files, their columns, exit codes and byte-identical
// telemetry for the same seed.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench/cli/cli.h"
#include "bench/io/errors.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Slurp;

using test::Cli;
using test::CliResult;

fs::path Dir(const std::string& name) { return test::FreshDir("run_test", name); }

const std::vector<std::string> kShort = {"--set", "episode.duration=2", "--set",
                                         "episode.settle_time=0.5"};

std::vector<std::string> Args(std::vector<std::string> head) {
  head.insert(head.end(), kShort.begin(), kShort.end());
  return head;
}

TEST(RunCliTest, WritesTelemetrySummaryAndManifest) {
  const fs::path d = Dir("files");
  const CliResult r = Cli(Args({"run", "configs/hover_arm_payload.ini", "--out", d.string()}));
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("base position     RMSE"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(d / "telemetry.csv"));
  ASSERT_TRUE(fs::exists(d / "summary.json"));
  ASSERT_TRUE(fs::exists(d / "manifest.json"));
  EXPECT_FALSE(fs::exists(d / "telemetry.csv.partial"));

  std::istringstream tel(Slurp(d / "telemetry.csv"));
  std::string header;
  std::getline(tel, header);
  for (const char* col : {"t[s]", "p_WB.x[m]", "q_WB.w[-]", "v_WB.z[m/s]", "p_ref.x[m]",
                          "p_WE.x[m]", "p_WE_des.z[m]", "q_cmd.0[rad]", "q_meas.2[rad]",
                          "omega_motor.3[rad/s]", "thrust_cmd[N]", "status"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  const std::size_t columns = std::count(header.begin(), header.end(), ',') + 1;
  std::string line;
  int rows = 0;
  while (std::getline(tel, line)) {
    ++rows;
    EXPECT_EQ(static_cast<std::size_t>(std::count(line.begin(), line.end(), ',') + 1), columns);
  }
  EXPECT_EQ(rows, 201);  // t = 0 and every 10 ms of 2 s, at 100 Hz

  const auto summary = nlohmann::json::parse(Slurp(d / "summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_TRUE(summary["metrics"].contains("base_rmse"));
  EXPECT_TRUE(summary["metrics"].contains("ee_std"));
  const auto manifest = nlohmann::json::parse(Slurp(d / "manifest.json"));
  EXPECT_EQ(manifest["bullet_version"], "3.24");
  EXPECT_EQ(manifest["config"]["payload.mass"], "0.2");
  EXPECT_EQ(manifest["config"]["episode.duration"], "2");
  EXPECT_EQ(manifest["seed"], 1);
}

// --duration S flies S as given, every digit of it (it was passed on with six decimals).
TEST(RunCliTest, DurationOptionKeepsEveryDigit) {
  const fs::path d = Dir("duration_digits");
  const CliResult r = Cli({"run", "configs/hover_arm_payload.ini", "--duration", "1.2345678",
                           "--set", "episode.settle_time=0.5", "--out", d.string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const auto manifest = nlohmann::json::parse(Slurp(d / "manifest.json"));
  EXPECT_EQ(manifest["config"]["episode.duration"], "1.2345678");
}

TEST(RunCliTest, SameSeedSameBytesDifferentSeedDifferentNoise) {
  const fs::path a = Dir("seed_a"), b = Dir("seed_b"), c = Dir("seed_c");
  ASSERT_EQ(Cli(Args({"run", "configs/hover_arm_payload.ini", "--seed", "7", "--out", a.string()})).code, 0);
  ASSERT_EQ(Cli(Args({"run", "configs/hover_arm_payload.ini", "--seed", "7", "--out", b.string()})).code, 0);
  ASSERT_EQ(Cli(Args({"run", "configs/hover_arm_payload.ini", "--seed", "8", "--out", c.string()})).code, 0);
  EXPECT_TRUE(test::SameFileBytes(a / "telemetry.csv", b / "telemetry.csv"));
  EXPECT_TRUE(test::SameFileBytes(a / "summary.json", b / "summary.json"));
  EXPECT_NE(Slurp(a / "telemetry.csv"), Slurp(c / "telemetry.csv"));
}

TEST(RunCliTest, BadOverridesExitTwoNamingTheKey) {
  const fs::path d = Dir("bad");
  CliResult r = Cli({"run", "configs/hover_arm_payload.ini", "--set", "payload.mas=0.3", "--out",
               d.string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("unknown key 'payload.mas' (did you mean 'payload.mass'"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(d));  // nothing written
  r = Cli({"run", "configs/hover_arm_payload.ini", "--set", "payload.mass=-1"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("key 'payload.mass' value '-1': expected a number in [0, 10] [kg]"),
            std::string::npos)
      << r.err;
  r = Cli({"run", "configs/hover_arm_payload.ini", "--controller", "pid"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("key 'controller.name' value 'pid': expected one of: px4"), std::string::npos)
      << r.err;
  r = Cli({"run"});
  EXPECT_EQ(r.code, kExitBadInput);
}

// the plain quadrotor at 240 Hz physics: 48 Hz telemetry rows, no arm lines in the summary;
// the default 100 Hz telemetry rate does not divide 240 Hz and is refused by name, like any
// other input error of the episode, before anything is written
TEST(RunCliTest, QuadrotorAt240HzWritesItsTelemetryRate) {
  const fs::path d = Dir("quad240");
  CliResult r = Cli(Args({"run", "configs/quadrotor_240hz.ini", "--out", d.string()}));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("end-effector      none (arm.enabled = false)"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("loop closure"), std::string::npos) << r.out;
  std::istringstream csv(Slurp(d / "telemetry.csv"));
  std::string line;
  std::vector<double> t;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) t.push_back(std::stod(line.substr(0, line.find(','))));
  ASSERT_EQ(t.size(), 97u);  // t = 0 and 2 s at 48 Hz
  EXPECT_NEAR(t[1] - t[0], 1.0 / 48.0, 1e-12);
  EXPECT_NEAR(t.back(), 2.0, 1e-12);

  const fs::path bad = Dir("quad240_bad");
  r = Cli(Args({"run", "configs/quadrotor_240hz.ini", "--set", "episode.telemetry_rate=100",
                "--out", bad.string()}));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("episode.telemetry_rate = 100 Hz: must divide the physics rate 240 Hz"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(bad));  // nothing written
  // so is any input error found while the episode is built (here a sensor rate)
  r = Cli(Args({"run", "configs/quadrotor_240hz.ini", "--set", "mocap.rate=50", "--out",
                bad.string()}));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("mocap.rate = 50 Hz does not divide the physics rate"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(bad));
  // a batch that keeps telemetry is refused the same way, before its directory exists
  r = Cli({"batch", "configs/quadrotor_240hz.ini", "--episodes", "2", "--set",
           "episode.telemetry_rate=100", "--telemetry", "all", "-q", "--out", bad.string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("episode.telemetry_rate = 100 Hz"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(bad));
}

}  // namespace
}  // namespace deltabench::bench
