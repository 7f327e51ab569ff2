// Timed events through `run`: a bad --event is exit code 2 and writes nothing; a scripted
// sequence gives byte-identical telemetry, each event in its row and in the manifest.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench/cli/cli.h"
#include "bench/io/csv.h"
#include "bench/io/errors.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Slurp;

fs::path Dir(const std::string& name) { return test::EmptyDir("events_cli_test", name); }

TEST(EventsCliTest, BadEventExitsTwoNamingItAndWritesNothing) {
  const fs::path d = Dir("bad_event");
  std::ostringstream out, err;
  const fs::path o = d / "out";
  const int code = RunCli(
      {"run", "configs/payload_release.ini", "--event", "1 payload.drop", "--out", o.string()}, out,
      err);
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_NE(err.str().find("--event #1: event '1 payload.drop': unknown event"), std::string::npos)
      << err.str();
  EXPECT_FALSE(fs::exists(o));
}

TEST(EventsTest, ScriptedSequenceGivesIdenticalTelemetry) {
  const std::vector<std::string> args = {
      "run",     "configs/payload_release.ini",
      "--set",   "episode.duration=3",
      "--set",   "events.release=1.2345 payload.release",
      "--event", "0.3 wind.speed=4",
      "--event", "0.5 wind.gust amplitude=2,1,0 rise=0.2 hold=0.1",
      "--event", "0.8 wind.direction=45",
      "--event", "1.6 payload.attach mass=0.1 attachment=cable cable_length=0.2",
      "--event", "2.0005 payload.belief mass=0.1",
      "--event", "2.5 controller.switch px4",
      "--event", "0 wind.speed=1"};
  std::string telemetry[2], manifest;
  for (int run = 0; run < 2; ++run) {
    const fs::path d = Dir("scripted_" + std::to_string(run));
    std::vector<std::string> a = args;
    a.push_back("--out");
    a.push_back((d / "out").string());
    std::ostringstream out, err;
    ASSERT_EQ(RunCli(a, out, err), kExitOk) << err.str() << out.str();
    telemetry[run] = Slurp(d / "out" / "telemetry.csv");
    manifest = Slurp(d / "out" / "manifest.json");
  }
  EXPECT_EQ(telemetry[0], telemetry[1]);
  std::cout << "measured: telemetry bytes " << telemetry[0].size() << "\n";

  // every event appears once, in the first row at or after its applied time
  std::istringstream tel(telemetry[0]);
  std::string line;
  std::getline(tel, line);
  const std::vector<std::string> header = CsvSplit(line);
  ASSERT_EQ(header.back(), "event");
  std::vector<std::pair<double, std::string>> rows;
  while (std::getline(tel, line)) {
    const std::vector<std::string> c = CsvSplit(line);
    ASSERT_EQ(c.size(), header.size()) << line;
    if (!c.back().empty()) rows.emplace_back(std::stod(c[0]), c.back());
  }
  const std::vector<std::pair<double, std::string>> expected = {
      {0.0, "0 wind.speed=1"},
      {0.3, "0.3 wind.speed=4"},
      {0.5, "0.5 wind.gust amplitude=2,1,0 rise=0.2 hold=0.1"},
      {0.8, "0.8 wind.direction=45"},
      {1.24, "1.235 payload.release"},  // tick 1235, between rows
      {1.6, "1.6 payload.attach mass=0.1 attachment=cable cable_length=0.2"},
      {2.01, "2.001 payload.belief mass=0.1"},
      {2.5, "2.5 controller.switch px4"}};
  ASSERT_EQ(rows.size(), expected.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_NEAR(rows[i].first, expected[i].first, 1e-9) << rows[i].second;
    EXPECT_EQ(rows[i].second, expected[i].second);
  }

  const auto m = nlohmann::json::parse(manifest);
  ASSERT_EQ(m["events"].size(), expected.size());
  EXPECT_EQ(m["events"][4]["text"], "1.2345 payload.release");
  EXPECT_DOUBLE_EQ(m["events"][4]["time"].get<double>(), 1.235);
  EXPECT_EQ(m["events"][0]["origin"], "--event #7");
}

}  // namespace
}  // namespace deltabench::bench
