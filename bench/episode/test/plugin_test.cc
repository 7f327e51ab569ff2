// Controller plug-ins (bench/plugin_controller.h): bad plug-ins fail at load with exit 2 and
// a message naming the file and what is wrong; a plug-in that fails in flight ends that
// episode with a status and a reason; the example plug-in flies through run and batch.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/cli/cli.h"
#include "bench/episode/episode.h"
#include "bench/io/errors.h"
#include "bench/episode/plugin_controller.h"
#include "bench/scenario/scenario.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Cli;
using test::CliResult;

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

TEST(PluginCliTest, BadPluginsExitTwoWithTheReason) {
  const struct {
    std::string path;
    std::string message;
  } cases[] = {
      {"no/such/libctrl.so", "no such file"},
      {DELTABENCH_BROKEN_MISSING_UPDATE, "does not export dbc_update()"},
      {DELTABENCH_BROKEN_ABI_VERSION, "plug-in ABI version 999, expected 1 to 2"},
  };
  for (const auto& c : cases) {
    for (const char* command : {"run", "batch"}) {
      const fs::path out = Dir(std::string("bad_") + command);
      std::vector<std::string> args = {
          command, "configs/vehicle.ini", "--controller-plugin", c.path, "--out", out.string()};
      if (std::string(command) == "batch") {
        args.insert(args.end(), {"--episodes", "2", "--jobs", "1", "--quiet"});
      }
      const CliResult r = Cli(args);
      EXPECT_EQ(r.code, 2) << command << " " << c.path;
      EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(c.path), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(out / "manifest.json")) << "nothing written";
    }
  }
}

TEST(PluginCliTest, BadPluginKeysExitTwoNamingTheKey) {
  const CliResult unknown = Cli({"run", "configs/vehicle.ini", "--controller-plugin",
                                 DELTABENCH_EXAMPLE_PLUGIN, "--set", "plugin.kq=2"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("dbc_create failed: unknown key 'kq'"), std::string::npos)
      << unknown.err;
  const CliResult range = Cli({"run", "configs/vehicle.ini", "--controller-plugin",
                               DELTABENCH_EXAMPLE_PLUGIN, "--set", "plugin.kp=-1"});
  EXPECT_EQ(range.code, 2);
  EXPECT_NE(range.err.find("key 'kp' value '-1': expected a number in [0, 100] 1/s^2"),
            std::string::npos)
      << range.err;
  // [plugin] keys without a plug-in, controller.name = plugin without a path
  const CliResult orphan = Cli({"run", "configs/vehicle.ini", "--set", "plugin.kp=2"});
  EXPECT_EQ(orphan.code, 2);
  EXPECT_NE(orphan.err.find("key 'plugin.kp': [plugin] keys are for a controller plug-in"),
            std::string::npos)
      << orphan.err;
  const CliResult no_path = Cli({"run", "configs/vehicle.ini", "--controller", "plugin"});
  EXPECT_EQ(no_path.code, 2);
  EXPECT_NE(no_path.err.find("controller.name = plugin needs controller.plugin = PATH"),
            std::string::npos)
      << no_path.err;
}

TEST(PluginCliTest, ReferenceMethodKeysAreCheckedNamingTheKey) {
  const CliResult bad =
      Cli({"run", "configs/vehicle.ini", "--set", "reference_method.ndob_cutoff_hz=60"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("reference_method.ndob_cutoff_hz = 60, expected in (0, "
                         "controller.outer_loop_rate / 2) Hz"),
            std::string::npos)
      << bad.err;
  const CliResult choice =
      Cli({"run", "configs/vehicle.ini", "--set", "reference_method.ndob_attitude=estimated"});
  EXPECT_EQ(choice.code, 2);
  EXPECT_NE(choice.err.find("key 'reference_method.ndob_attitude' value 'estimated': expected "
                            "one of: measured, commanded"),
            std::string::npos)
      << choice.err;
  const CliResult keys = Cli({"keys"});
  EXPECT_EQ(keys.code, 0);
  for (const char* key : {"reference_method.ndob_gain", "reference_method.eso_bandwidth",
                          "reference_method.attitude.roll_p", "reference_method.effector_high_pass",
                          "controller.plugin"}) {
    EXPECT_NE(keys.out.find(key), std::string::npos) << key;
  }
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

TEST(PluginCliTest, FailingPluginIsAnEpisodeStatusNotACrash) {
  const CliResult run = Cli({"run", "configs/vehicle.ini", "--controller-plugin",
                             DELTABENCH_BROKEN_ERROR, "--duration", "2"});
  EXPECT_EQ(run.code, 1);  // ended early
  EXPECT_NE(run.out.find("status            controller_error: plug-in "), std::string::npos)
      << run.out;
  // in a batch the failed episodes are results
  const fs::path out = Dir("batch_nan");
  const CliResult batch = Cli({"batch", "configs/vehicle.ini", "--controller-plugin",
                               DELTABENCH_BROKEN_NAN, "--set", "episode.duration=2", "--episodes",
                               "2", "--jobs", "2", "--quiet", "--out", out.string()});
  ASSERT_EQ(batch.code, 0) << batch.err;
  const std::string csv = Slurp(out / "episodes.csv");
  EXPECT_NE(csv.find("non_finite"), std::string::npos) << csv;
}

TEST(PluginCliTest, ExamplePluginFliesInRunAndBatch) {
  const fs::path run_out = Dir("example_run");
  const CliResult run =
      Cli({"run", "configs/vehicle.ini", "--controller-plugin", DELTABENCH_EXAMPLE_PLUGIN, "--set",
           "plugin.kp=4", "--duration", "3", "--out", run_out.string()});
  ASSERT_EQ(run.code, 0) << run.err << run.out;
  EXPECT_NE(run.out.find("controller example_pd"), std::string::npos) << run.out;
  const std::string manifest = Slurp(run_out / "manifest.json");
  EXPECT_NE(manifest.find("\"controller\": \"example_pd\""), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("\"kp\": \"4\""), std::string::npos) << manifest;

  const fs::path batch_out = Dir("example_batch");
  const CliResult batch =
      Cli({"batch", "configs/vehicle.ini", "--controller-plugin", DELTABENCH_EXAMPLE_PLUGIN,
           "--set", "episode.duration=2", "--episodes", "2", "--jobs", "2", "--quiet", "--out",
           batch_out.string()});
  ASSERT_EQ(batch.code, 0) << batch.err;
  const std::string csv = Slurp(batch_out / "episodes.csv");
  EXPECT_NE(csv.find("\n0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find(",ok,", csv.find(",ok,") + 1) != std::string::npos, true) << csv;
  for (const char* failed : {"non_finite", "controller_error", "position_bound"}) {
    EXPECT_EQ(csv.find(failed), std::string::npos) << csv;
  }
}

// ABI version 2 appends the state estimate to dbc_observation; a version-1 plug-in keeps
// working unchanged. The example built as version 1 flies on the mocap fields, the example
// (version 2) on the estimate: with estimator.type = raw the estimate is the mocap sample, so
// the two fly the same episode to the same bytes; with the EKF they differ (the version-2
// plug-in sees the estimate).
TEST(PluginEpisodeTest, VersionOnePluginsKeepWorkingAndVersionTwoSeesTheEstimate) {
  EXPECT_EQ(LoadPluginLibrary(DELTABENCH_EXAMPLE_PLUGIN_V1)->abi, 1u);
  EXPECT_EQ(LoadPluginLibrary(DELTABENCH_EXAMPLE_PLUGIN)->abi, 2u);
  std::string telemetry[2][2];
  const char* types[2] = {"raw", "ekf"};
  const char* plugins[2] = {DELTABENCH_EXAMPLE_PLUGIN_V1, DELTABENCH_EXAMPLE_PLUGIN};
  for (int e = 0; e < 2; ++e) {
    for (int v = 0; v < 2; ++v) {
      const fs::path out = Dir(std::string("abi_") + types[e] + std::to_string(v));
      const CliResult r = Cli({"run", "configs/vehicle.ini", "--controller-plugin", plugins[v],
                               "--set", std::string("estimator.type=") + types[e], "--set",
                               "plugin.mass=1.382", "--duration", "2", "--out", out.string()});
      ASSERT_EQ(r.code, 0) << r.err;
      telemetry[e][v] = Slurp(out / "telemetry.csv");
      ASSERT_FALSE(telemetry[e][v].empty());
    }
  }
  EXPECT_EQ(telemetry[0][0], telemetry[0][1]);  // raw: the same episode
  EXPECT_NE(telemetry[1][0], telemetry[1][1]);  // ekf: the version-2 plug-in flies on it
}

}  // namespace
}  // namespace deltabench::bench
