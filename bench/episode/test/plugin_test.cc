// Controller plug-ins (bench/plugin_controller.h): bad plug-ins fail at load with a message
// naming the file and what is wrong; a plug-in that fails in flight ends that episode with a
// status and a reason; plug-ins of both ABI versions fly. Through the command line (exit
// codes, run and batch, the manifest): bench/cli/test/plugin_cli_test.cc.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/episode/plugin_controller.h"
#include "bench/io/errors.h"
#include "bench/scenario/scenario.h"
#include "tests/test_files.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) { return test::FreshDir("plugin_test", name); }

using test::Slurp;

std::string LoadError(const std::string& path) {
  try {
    (void)LoadPluginLibrary(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PluginLoadTest, MissingFileNamesThePath) {
  const std::string msg = LoadError("no/such/libctrl.so");
  EXPECT_NE(msg.find("controller.plugin = 'no/such/libctrl.so': no such file"), std::string::npos)
      << msg;
}

TEST(PluginLoadTest, MissingSymbolIsNamed) {
  const std::string msg = LoadError(DELTABENCH_BROKEN_MISSING_UPDATE);
  EXPECT_NE(msg.find(DELTABENCH_BROKEN_MISSING_UPDATE), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not export dbc_update()"), std::string::npos) << msg;
}

TEST(PluginLoadTest, WrongAbiVersionShowsFoundAndExpected) {
  const std::string msg = LoadError(DELTABENCH_BROKEN_ABI_VERSION);
  EXPECT_NE(msg.find("plug-in ABI version 999, expected 1 to 2"), std::string::npos) << msg;
}

TEST(PluginLoadTest, NameIsDbcNameOrTheFileStem) {
  EXPECT_EQ(LoadPluginLibrary(DELTABENCH_EXAMPLE_PLUGIN)->name, "example_pd");
  EXPECT_EQ(LoadPluginLibrary(DELTABENCH_BROKEN_NAN)->name,
            fs::path(DELTABENCH_BROKEN_NAN).stem().string());
}

ScenarioConfig WithPlugin(const std::string& path, double duration) {
  return LoadScenario("configs/vehicle.ini", {"controller.plugin=" + path, "controller.name=plugin",
                                              "episode.duration=" + std::to_string(duration)});
}

TEST(PluginEpisodeTest, NanCommandEndsTheEpisodeAsNonFinite) {
  const EpisodeResult r = RunEpisode(WithPlugin(DELTABENCH_BROKEN_NAN, 3.0));
  EXPECT_EQ(StatusName(r.status), "non_finite");
  EXPECT_NE(r.reason.find("controller returned a non-finite command at t = 1 s"), std::string::npos)
      << r.reason;
}

TEST(PluginEpisodeTest, ErrorReturnEndsTheEpisodeAsControllerError) {
  const EpisodeResult r = RunEpisode(WithPlugin(DELTABENCH_BROKEN_ERROR, 3.0));
  EXPECT_EQ(StatusName(r.status), "controller_error");
  EXPECT_NE(r.reason.find("dbc_update returned 3 at t = 0.5 s: estimator diverged (test)"),
            std::string::npos)
      << r.reason;
}

// ABI version 2 appends the state estimate to dbc_observation; a version-1 plug-in keeps
// working unchanged. The example built as version 1 flies on the mocap fields, the example
// (version 2) on the estimate: with estimator.type = raw the estimate is the mocap sample, so
// the two fly the same episode to the same bytes; with the EKF they differ (the version-2
// plug-in sees the estimate). Both start cold (episode.start = still_air): the version-1
// build has no dbc_trim, so a trimmed start would set the two apart for that reason.
TEST(PluginEpisodeTest, VersionOnePluginsKeepWorkingAndVersionTwoSeesTheEstimate) {
  EXPECT_EQ(LoadPluginLibrary(DELTABENCH_EXAMPLE_PLUGIN_V1)->abi, 1u);
  EXPECT_EQ(LoadPluginLibrary(DELTABENCH_EXAMPLE_PLUGIN)->abi, 2u);
  std::string telemetry[2][2];
  const char* types[2] = {"raw", "ekf"};
  const char* plugins[2] = {DELTABENCH_EXAMPLE_PLUGIN_V1, DELTABENCH_EXAMPLE_PLUGIN};
  for (int e = 0; e < 2; ++e) {
    for (int v = 0; v < 2; ++v) {
      const fs::path out = Dir(std::string("abi_") + types[e] + std::to_string(v));
      fs::create_directories(out);
      const ScenarioConfig config =
          LoadScenario("configs/vehicle.ini",
                       {"controller.plugin=" + std::string(plugins[v]), "controller.name=plugin",
                        std::string("estimator.type=") + types[e], "plugin.mass=1.382",
                        "episode.start=still_air", "episode.duration=2"});
      EpisodeOptions options;
      options.telemetry_path = (out / "telemetry.csv").string();
      const EpisodeResult r = RunEpisode(config, options);
      ASSERT_EQ(r.status, EpisodeStatus::kOk) << r.reason;
      telemetry[e][v] = Slurp(out / "telemetry.csv");
      ASSERT_FALSE(telemetry[e][v].empty());
    }
  }
  EXPECT_EQ(telemetry[0][0], telemetry[0][1]);  // raw: the same episode
  EXPECT_NE(telemetry[1][0], telemetry[1][1]);  // ekf: the version-2 plug-in flies on it
}

}  // namespace
}  // namespace deltabench::bench
