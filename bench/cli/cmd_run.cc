// deltabench run: one episode, its summary, telemetry, summary.json and manifest.json.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/options.h"
#include "bench/episode/episode.h"
#include "bench/episode/plugin_controller.h"
#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/scenario/events.h"
#include "bench/scenario/manifest.h"
#include "bench/scenario/scenario.h"
#include "bench/snapshot/snapshots.h"

namespace deltabench::bench {

void PrintEpisodeSummary(std::ostream& out, const ScenarioConfig& config, const EpisodeResult& r,
                         double wall_s) {
  const EpisodeMetrics& m = r.metrics;
  char arm[256] = "  end-effector      none (arm.enabled = false)\n";
  if (config.vehicle.arm.enabled) {
    std::snprintf(arm, sizeof arm,
                  "  end-effector      RMSE %.3f mm   std %.3f mm   max %.3f mm (%s)\n"
                  "  loop closure max  %.2e m\n",
                  m.ee_rmse * 1e3, m.ee_std * 1e3, m.ee_max_error * 1e3,
                  config.reference.effector_frame == control::Reference::EffectorFrame::kWorld
                      ? "world reference"
                      : "arm-frame reference, placed at the actual base",
                  m.closure_error_max);
  }
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "controller %s, seed %llu, %.2f s simulated (metrics after %.2f s)\n"
                "  status            %s%s%s\n"
                "  base position     RMSE %.3f mm   max %.3f mm\n"
                "%s"
                "  max tilt          %.2f deg\n"
                "  saturation        motors %.3f s   servos %.3f s\n"
                "  wall time         %.2f s (%.0fx real time)\n",
                ControllerDisplayName(config).c_str(), static_cast<unsigned long long>(r.seed),
                m.duration, config.episode.settle_time, StatusName(r.status).c_str(),
                r.reason.empty() ? "" : ": ", r.reason.c_str(), m.base_rmse * 1e3,
                m.base_max_error * 1e3, arm, m.max_tilt * 180.0 / M_PI, m.motor_saturation_time,
                m.servo_saturation_time, wall_s, m.duration / std::max(wall_s, 1e-9));
  out << buf;
  const EpisodeStartRecord& start = r.start;
  if (start.mode == StartMode::kTrimmed) {
    const Eigen::Vector3d z_B = start.trim.q_WB * Eigen::Vector3d::UnitZ();
    std::snprintf(buf, sizeof buf,
                  "  start             trimmed in %.2f m/s mean wind (tilt %.2f deg, thrust "
                  "%.3f N); controller %s\n",
                  start.mean_wind_W.norm(), std::acos(std::clamp(z_B.z(), -1.0, 1.0)) * 180.0 / M_PI,
                  start.trim.thrust, start.controller_trimmed ? "trimmed" : "cold");
  } else {
    std::snprintf(buf, sizeof buf, "  start             still air (controller and estimator cold)\n");
  }
  out << buf;
}

int RunCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& /*err*/) {
  CommandLine cl("run");
  std::string config_path;
  std::vector<std::string> sets;
  std::vector<std::string> event_texts;
  std::string out_dir;
  std::string controller;
  std::string plugin;
  std::uint64_t seed = 0;
  double duration = 0.0;
  cl.options().add_options()("config", po::value(&config_path), "scenario file")(
      "set", po::value(&sets)->composing(), "override a key: --set payload.mass=0.4")(
      "event", po::value(&event_texts)->composing(),
      "timed event 'T NAME [k=v ...]', repeatable: --event \"2.0 payload.release\"")(
      "seed", po::value(&seed), "episode seed (default: episode.seed of the config)")(
      "controller", po::value(&controller), "controller name (same as --set controller.name=)")(
      "controller-plugin", po::value(&plugin),
      "fly a controller plug-in .so (control/plugin_abi.h; its keys: the [plugin] section)")(
      "duration", po::value(&duration), "simulated time [s] (same as --set episode.duration=)")(
      "out", po::value(&out_dir), "output directory: telemetry.csv, summary.json, manifest.json");
  SnapshotArgs snapshot_args;
  AddSnapshotOptions(cl.options(), &snapshot_args);
  cl.positional().add("config", 1);
  const char* usage =
      "run CONFIG [--set key=value ...] [--event 'T NAME ...' ...] [--seed N] [--controller NAME]"
      " [--controller-plugin PATH] [--out DIR]";
  if (!cl.Parse(args, out, usage,
                "Flies one episode and prints its summary. With --out, writes DIR/telemetry.csv\n"
                "(rows at episode.telemetry_rate, 100 Hz by default; units in the header),\n"
                "DIR/summary.json and DIR/manifest.json.\n"
                "Exit code 0 when the episode ran to its end, 1 when it ended early (the status\n"
                "says why), 2 for bad input.\n"
                "Events (--event, after the config's [events]): payload.release, payload.attach\n"
                "[mass= shape= ... belief=update], payload.belief mass=M, wind.speed=V,\n"
                "wind.direction=DEG, wind.gust amplitude=x,y,z [rise= hold= fall=],\n"
                "controller.switch NAME; each applies at tick ceil(T / world.dt)."))
    return kExitOk;
  if (config_path.empty()) cl.Fail("missing CONFIG");
  if (cl.Given("controller-plugin")) {
    sets.insert(sets.begin(), {"controller.plugin=" + plugin, "controller.name=plugin"});
  }
  if (cl.Given("controller")) sets.push_back("controller.name=" + controller);
  if (cl.Given("duration")) sets.push_back("episode.duration=" + std::to_string(duration));
  if (cl.Given("seed")) sets.push_back("episode.seed=" + std::to_string(seed));
  ScenarioConfig config = LoadScenario(config_path, sets);
  for (std::size_t i = 0; i < event_texts.size(); ++i) {
    config.events.push_back(
        {"--event " + std::to_string(i + 1), event_texts[i], "--event #" + std::to_string(i + 1)});
  }
  CheckEpisode(config, !out_dir.empty());  // every input error before anything is written

  const std::unique_ptr<EpisodeSnapshotter> snapshotter =
      MakeRunSnapshotter(snapshot_args, config, out_dir);  // before anything is written

  EpisodeOptions options;
  if (!out_dir.empty()) {
    PrepareOutputDir(out_dir);
    options.telemetry_path = out_dir + "/telemetry.csv.partial";
    if (snapshotter) snapshotter->Attach(&options);
  }
  const auto start = std::chrono::steady_clock::now();
  const EpisodeResult result = RunEpisode(config, options);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrintEpisodeSummary(out, config, result, wall);
  if (snapshotter) out << "  snapshots         " << snapshotter->Describe() << "\n";

  if (!out_dir.empty()) {
    std::vector<std::string> cmdline = {"deltabench", "run"};
    cmdline.insert(cmdline.end(), args.begin(), args.end());
    std::filesystem::rename(options.telemetry_path, out_dir + "/telemetry.csv");
    WriteFileAtomic(out_dir + "/summary.json", ResultJson(result).dump(2) + "\n");
    nlohmann::ordered_json manifest = Manifest(config, config_path, cmdline);
    manifest["start"] = StartJson(result.start);
    WriteFileAtomic(out_dir + "/manifest.json", manifest.dump(2) + "\n");
    out << "  wrote             " << out_dir << "/{telemetry.csv, summary.json, manifest.json}\n";
  }
  return result.status == EpisodeStatus::kOk ? kExitOk : kExitFailure;
}

}  // namespace deltabench::bench
