// The interactive viewer: its session (live events recorded at their ticks replay
// exactly) and `deltabench view` driven by a script under xvfb-run (screenshot, saved
// event script, telemetry identical to a headless `deltabench run` of the saved events).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/render/image.h"
#include "bench/scenario/scenario.h"
#include "bench/viewer/viewer_session.h"
#include "tests/test_support.h"

namespace deltabench::viewer {
namespace {

namespace fs = std::filesystem;

using test::Slurp;

std::vector<std::string> EventLines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

// waits (up to 20 s) until the episode's state is at `tick` or the episode ended
Frame WaitForTick(const Session& session, std::int64_t tick) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    Frame f = session.Snapshot();
    if (f.tick >= tick || f.finished) return f;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return session.Snapshot();
}

TEST(ViewerSessionTest, LiveEventsApplyAtTheTickReachedAndReplayExactly) {
  const fs::path dir = test::FreshDir("viewer_test", "viewer_session");
  fs::create_directories(dir);
  const bench::ScenarioConfig config =
      bench::LoadScenario("configs/hover_arm_payload.ini", {"episode.duration=1.5"});
  Session session(config);
  session.SetTelemetryPath((dir / "live.csv").string());
  session.Restart();
  EXPECT_EQ(WaitForTick(session, 0).tick, 0);
  // paused at tick 0: the episode does not advance
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(session.Snapshot().tick, 0);

  session.SetAllowedTick(437);
  EXPECT_EQ(WaitForTick(session, 437).tick, 437);
  EXPECT_EQ(session.Submit("wind.speed=5"), "");
  EXPECT_NE(session.Submit("payload.attach mass=0.1").find("already attached"), std::string::npos);
  EXPECT_EQ(session.Submit("payload.release"), "");
  EXPECT_NE(session.Submit("payload.release").find("no payload"), std::string::npos);
  EXPECT_NE(session.Submit("wind.nonsense=1"), "");  // a syntax error is refused
  session.SetAllowedTick(900);
  EXPECT_EQ(WaitForTick(session, 900).tick, 900);
  EXPECT_EQ(session.Submit("payload.attach mass=0.12"), "");
  session.SetAllowedTick(INT64_MAX);
  const Frame end = WaitForTick(session, INT64_MAX);
  ASSERT_TRUE(end.finished);
  EXPECT_EQ(end.status, "ok");
  EXPECT_EQ(end.tick, 1500);
  EXPECT_TRUE(end.payload_attached);
  const std::vector<std::string> recorded = session.Recorded();
  EXPECT_EQ(recorded, (std::vector<std::string>{"0.437 wind.speed=5", "0.437 payload.release",
                                                "0.9 payload.attach mass=0.12"}));
  session.Stop();

  // the same events given up front (as `run --event`) give the same telemetry bytes
  bench::ScenarioConfig replay = config;
  for (const std::string& text : recorded) replay.events.push_back({"replay", text, "test"});
  bench::EpisodeOptions options;
  options.telemetry_path = (dir / "replay.csv").string();
  EXPECT_EQ(bench::RunEpisode(replay, options).status, bench::EpisodeStatus::kOk);
  const std::string live = Slurp(dir / "live.csv");
  EXPECT_GT(live.size(), 10000u);
  EXPECT_EQ(live, Slurp(dir / "replay.csv"));
}

TEST(ViewerSessionTest, ScriptEventsApplyAtTheirTicksAndResetForgetsLiveOnes) {
  const bench::ScenarioConfig config =
      bench::LoadScenario("configs/hover_arm_payload.ini", {"episode.duration=0.5"});
  Session session(config);
  session.SetScript({bench::ParseEvent("0.2004 wind.direction=90", "test", config)});
  session.Restart();
  session.SetAllowedTick(100);
  EXPECT_EQ(WaitForTick(session, 100).tick, 100);
  EXPECT_EQ(session.Submit("wind.speed=2"), "");
  session.SetAllowedTick(INT64_MAX);
  ASSERT_TRUE(WaitForTick(session, INT64_MAX).finished);
  // 0.2004 s applies at tick ceil(200.4) = 201
  EXPECT_EQ(session.Recorded(),
            (std::vector<std::string>{"0.1 wind.speed=2", "0.201 wind.direction=90"}));
  session.Restart();  // reset: the live change is gone, the script stays
  session.SetAllowedTick(INT64_MAX);
  ASSERT_TRUE(WaitForTick(session, INT64_MAX).finished);
  EXPECT_EQ(session.Recorded(), (std::vector<std::string>{"0.201 wind.direction=90"}));
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

int Shell(const std::vector<std::string>& args, const fs::path& log) {
  std::string cmd;
  for (const std::string& a : args) cmd += Quote(a) + " ";
  cmd += "> " + Quote(log.string()) + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ViewerCliTest, ScriptedSessionScreenshotAndSavedEventsReplayHeadless) {
  if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "xvfb-run is not installed";
  }
  const fs::path dir = test::FreshDir("viewer_test", "viewer_cli");
  fs::create_directories(dir);
  const std::vector<std::string> script = {"0.5 wind.speed=4", "1 payload.release",
                                           "1.8 payload.attach mass=0.15",
                                           "2.2 wind.gust amplitude=2,0,0 rise=0.3"};
  {
    std::ofstream s(dir / "script.txt");
    s << "# a scripted session\n\n";
    for (const std::string& line : script) s << line << "\n";
  }
  const std::string config = "configs/hover_arm_payload.ini";
  const int code = Shell({"xvfb-run", "-a", "-s", "-screen 0 1024x768x24", DELTABENCH_BINARY,
                          "view", config, "--set", "episode.duration=3", "--script",
                          (dir / "script.txt").string(), "--exit-after", "3", "--screenshot",
                          (dir / "s.png").string(), "--save-events", (dir / "ev.txt").string(),
                          "--telemetry", (dir / "view.csv").string(), "--size", "640x360"},
                         dir / "view.log");
  const std::string log = Slurp(dir / "view.log");
  if (code == 2 && log.find("cannot open a window") != std::string::npos) {
    GTEST_SKIP() << "no GL window under xvfb-run: " << log;
  }
  ASSERT_EQ(code, 0) << log;

  // the screenshot: the window's size, and not blank (the scene and the panels)
  const render::Image img = render::ReadPng((dir / "s.png").string());
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 360);
  std::set<std::uint32_t> colours;
  std::size_t dark = 0;  // ImGui's dark panels
  for (std::size_t i = 0; i + 2 < img.rgb.size(); i += 3) {
    colours.insert(static_cast<std::uint32_t>(img.rgb[i] << 16 | img.rgb[i + 1] << 8 | img.rgb[i + 2]));
    if (img.rgb[i] + img.rgb[i + 1] + img.rgb[i + 2] < 150) ++dark;
  }
  EXPECT_GT(colours.size(), 200u);
  const double dark_fraction = static_cast<double>(dark) / (640.0 * 360.0);
  EXPECT_GT(dark_fraction, 0.15);
  EXPECT_LT(dark_fraction, 0.85);

  // the saved script: the scripted changes at their applied times
  EXPECT_EQ(EventLines(dir / "ev.txt"), script);

  // headless: the saved events and the script give the viewer's telemetry, byte for byte
  const auto run = [&](const std::vector<std::string>& events, const std::string& name) {
    std::vector<std::string> args = {DELTABENCH_BINARY, "run",  config, "--set",
                                     "episode.duration=3", "--out", (dir / name).string()};
    for (const std::string& e : events) {
      args.push_back("--event");
      args.push_back(e);
    }
    EXPECT_EQ(Shell(args, dir / (name + ".log")), 0) << Slurp(dir / (name + ".log"));
    return Slurp(dir / name / "telemetry.csv");
  };
  const std::string viewer_csv = Slurp(dir / "view.csv");
  const std::string saved_csv = run(EventLines(dir / "ev.txt"), "saved");
  EXPECT_GT(saved_csv.size(), 10000u);
  EXPECT_EQ(saved_csv, viewer_csv);
  EXPECT_EQ(run(script, "script"), saved_csv);
  EXPECT_NE(run({}, "none"), saved_csv);  // the events changed the flight
}

}  // namespace
}  // namespace deltabench::viewer
