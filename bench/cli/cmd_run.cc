// deltabench run: one episode, its summary, telemetry, summary.json and manifest.json.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "bench/cli/commands.h"
#include "bench/cli/mc_options.h"
#include "bench/cli/options.h"
#include "bench/cli/run_command.h"
#include "bench/cli/snapshot_options.h"
#include "bench/episode/episode.h"
#include "bench/episode/plugin_controller.h"
#include "bench/io/atomic_file.h"
#include "bench/io/child_process.h"
#include "bench/io/errors.h"
#include "bench/io/output_dir.h"
#include "bench/montecarlo/batch.h"
#include "bench/scenario/events.h"
#include "bench/scenario/manifest.h"
#include "bench/scenario/plugin_library.h"
#include "bench/scenario/scenario.h"
#include "bench/snapshot/snapshots.h"
#include "common/number_text.h"

namespace deltabench::bench {

namespace {

// what the episode's process sends back: its exit code, its wall time, then what it wrote on
// the two streams and summary.json's text, each after its size
// ("CODE\nWALL\nSIZE\nOUT SIZE\nERR SIZE\nSUMMARY")
std::string EncodeChildOutput(const RunOutcome& o) {
  std::string text = std::to_string(o.code) + "\n" + FormatDouble(o.wall_s) + "\n";
  for (const std::string* part : {&o.out, &o.err, &o.summary}) {
    text += std::to_string(part->size()) + "\n" + *part;
  }
  return text;
}

RunOutcome DecodeChildOutput(const std::string& text) {
  RunOutcome o;
  std::size_t at = 0;
  const auto line = [&]() {
    const std::size_t end = text.find('\n', at);
    const std::string l = text.substr(at, end - at);
    at = end + 1;
    return l;
  };
  o.code = std::stoi(line());
  o.wall_s = std::stod(line());
  for (std::string* part : {&o.out, &o.err, &o.summary}) {
    const std::size_t n = std::stoul(line());
    *part = text.substr(at, n);
    at += n;
  }
  o.flew = !o.summary.empty();
  return o;
}

}  // namespace

// how the episode started: the trim it began in and whether the controller took it
void PrintStart(std::ostream& out, const EpisodeResult& r) {
  char buf[256];
  const EpisodeStartRecord& start = r.start;
  if (start.mode == StartMode::kTrimmed) {
    const Eigen::Vector3d z_B = start.trim.q_WB * Eigen::Vector3d::UnitZ();
    std::snprintf(buf, sizeof buf,
                  "  start             trimmed in %.2f m/s mean wind (tilt %.2f deg, thrust "
                  "%.3f N); controller %s\n",
                  start.mean_wind_W.norm(),
                  std::acos(std::clamp(z_B.z(), -1.0, 1.0)) * 180.0 / M_PI, start.trim.thrust,
                  start.controller_trimmed ? "trimmed" : "cold");
  } else {
    std::snprintf(buf, sizeof buf,
                  "  start             still air (controller and estimator cold)\n");
  }
  out << buf;
}

void PrintEpisodeSummary(std::ostream& out, const ScenarioConfig& config, const EpisodeResult& r,
                         double wall_s) {
  const EpisodeMetrics& m = r.metrics;
  char head[1024];
  std::snprintf(head, sizeof head,
                "controller %s, seed %llu, %.2f s simulated (metrics after %.2f s)\n"
                "  status            %s%s%s\n",
                ControllerDisplayName(config).c_str(), static_cast<unsigned long long>(r.seed),
                m.duration, config.episode.settle_time, StatusName(r.status).c_str(),
                r.reason.empty() ? "" : ": ", r.reason.c_str());
  char wall[128];
  std::snprintf(wall, sizeof wall, "  wall time         %.2f s (%.0fx real time)\n", wall_s,
                m.duration / std::max(wall_s, 1e-9));
  out << head;
  if (std::isnan(m.base_rmse)) {
    // no tick after the settle time: no windowed metric
    out << "  metrics           none: the episode ended before episode.settle_time\n" << wall;
    PrintStart(out, r);
    return;
  }
  char arm[256] = "  end-effector      none (arm.enabled = false)\n";
  if (config.vehicle.arm.enabled) {
    std::snprintf(arm, sizeof arm,
                  "  end-effector      RMSE %.3f mm   std %.3f mm   max %.3f mm (%s)\n"
                  "  loop closure max  %.2e m\n",
                  m.ee_rmse * 1e3, m.ee_std * 1e3, m.ee_max_error * 1e3,
                  config.reference.effector_frame == messages::Reference::EffectorFrame::kWorld
                      ? "world reference"
                      : "arm-frame reference, placed at the actual base",
                  m.closure_error_max);
  }
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "  base position     RMSE %.3f mm   max %.3f mm\n"
                "%s"
                "  max tilt          %.2f deg\n"
                "  saturation        motors %.3f s   servos %.3f s\n",
                m.base_rmse * 1e3, m.base_max_error * 1e3, arm, m.max_tilt * 180.0 / M_PI,
                m.motor_saturation_time, m.servo_saturation_time);
  out << buf << wall;
  PrintStart(out, r);
}

namespace {

// the command line of `run`
struct RunArgs {
  std::string config_path;
  std::vector<std::string> sets;  ///< with the overrides of the options that name a key
  std::vector<std::string> event_texts;
  std::string script;
  bool script_given{false};
  std::string out_dir;
  double episode_timeout{0.0};
  SnapshotArgs snapshots;
};

// --controller-plugin, --controller, --duration and --seed as the overrides they stand for:
// the plug-in's before the --set ones, the others after them
struct KeyOptions {
  std::string controller;
  std::string plugin;
  std::string seed;
  double duration{0.0};
};

void AddKeyOptionSets(const CommandLine& cl, const KeyOptions& k, std::vector<std::string>* sets) {
  if (cl.Given("controller-plugin")) {
    sets->insert(sets->begin(), {"controller.plugin=" + k.plugin, "controller.name=plugin"});
  }
  if (cl.Given("controller")) sets->push_back("controller.name=" + k.controller);
  if (cl.Given("duration")) sets->push_back("episode.duration=" + FormatDouble(k.duration));
  if (cl.Given("seed")) sets->push_back("episode.seed=" + std::to_string(ParseSeedOption(k.seed)));
}

// Parses `args` into *r; false after --help (printed on `out`).
bool ParseRunArgs(const std::vector<std::string>& args, std::ostream& out, RunArgs* r) {
  CommandLine cl("run");
  KeyOptions k;
  cl.options().add_options()("config", po::value(&r->config_path), "scenario file")(
      "set", po::value(&r->sets)->composing(), "override a key: --set payload.mass=0.4")(
      "event", po::value(&r->event_texts)->composing(),
      "timed event 'T NAME [k=v ...]', repeatable: --event \"2.0 payload.release\"")(
      "script", po::value(&r->script),
      "event script: one event 'T NAME [k=v ...]' per line (as view --save-events and falsify "
      "write), applied after the config's [events] and before --event")(
      "seed", po::value(&k.seed),
      "episode seed, an integer in [0, 2^64-1] (default: episode.seed of the config)")(
      "controller", po::value(&k.controller), "controller name (same as --set controller.name=)")(
      "controller-plugin", po::value(&k.plugin),
      "fly a controller plug-in .so (control/plugin_abi.h; its keys: the [plugin] section)")(
      "duration", po::value(&k.duration), "simulated time [s] (same as --set episode.duration=)")(
      "episode-timeout", po::value(&r->episode_timeout), EpisodeTimeoutHelp().c_str())(
      "out", po::value(&r->out_dir),
      "output directory: telemetry.csv, summary.json, manifest.json");
  AddSnapshotOptions(cl.options(), &r->snapshots);
  cl.positional().add("config", 1);
  const char* usage =
      "run CONFIG [--set key=value ...] [--script FILE] [--event 'T NAME ...' ...] [--seed N]\n"
      "           [--controller NAME]"
      " [--controller-plugin PATH] [--episode-timeout S] [--out DIR]";
  if (!cl.Parse(args, out, usage,
                "Flies one episode and prints its summary. With --out, writes DIR/telemetry.csv\n"
                "(rows at episode.telemetry_rate, 100 Hz by default; units in the header),\n"
                "DIR/summary.json and DIR/manifest.json.\n"
                "Exit code 0 when the episode ran to its end, 1 when it ended early (the status\n"
                "says why), ran past --episode-timeout, its controller plug-in crashed or exited\n"
                "(it flies in a process of its own) or an output could not be written, 2 for\n"
                "bad input or an output directory in use or of another kind.\n"
                "Events (--event, after the config's [events]): payload.release, payload.attach\n"
                "[mass= shape= ... belief=update], payload.belief mass=M, wind.speed=V,\n"
                "wind.direction=DEG, wind.gust amplitude=x,y,z [rise= hold= fall=],\n"
                "controller.switch NAME; each applies at tick ceil(T / world.dt)."))
    return false;
  if (r->config_path.empty()) cl.Fail("missing CONFIG");
  AddKeyOptionSets(cl, k, &r->sets);
  r->script_given = cl.Given("script");
  return true;
}

// The scenario `run` flies: the config with its overrides, then the events of --script and
// --event; every input error (snapshots included) is found here, before anything is written.
ScenarioConfig RunScenario(const RunArgs& r) {
  ScenarioConfig config = LoadScenario(r.config_path, r.sets);
  if (r.script_given) {
    for (EventEntry& e : ReadEventScript(r.script, "--script"))
      config.events.push_back(std::move(e));
  }
  for (std::size_t i = 0; i < r.event_texts.size(); ++i) {
    config.events.push_back({"--event " + std::to_string(i + 1), r.event_texts[i],
                             "--event #" + std::to_string(i + 1)});
  }
  CheckEpisode(config, !r.out_dir.empty());
  if (!r.snapshots.at.empty()) {
    if (r.out_dir.empty()) throw InputError("--snapshot-at needs --out DIR (the frames go there)");
    // the times, size, camera and a rendering probe (in a child: no GL context here, since
    // the episode's process, forked from this one, makes its own)
    CheckBatchSnapshots(r.snapshots, config);
  }
  return config;
}

// the files of a run's record: what `run` replaces in its directory
bool RunFile(const std::string& name) {
  return name == "manifest.json" || name == "summary.json" || name == "telemetry.csv" ||
         (name.rfind("snapshot_", 0) == 0 &&
          name.find(kTemporarySuffix) == std::string::npos);  // its frames
}

// Flies the episode, prints its summary on `out` and (with an output directory) writes
// summary.json and manifest.json into `write_dir` (the output directory's staging directory);
// returns the exit code and summary.json's text. Runs in the episode's own process.
RunOutcome FlyRun(const RunJob& job, const std::string& write_dir, EpisodeOptions options,
                  std::ostream& out) {
  const std::unique_ptr<EpisodeSnapshotter> snapshotter =
      MakeRunSnapshotter(job.snapshots, job.config, write_dir);
  if (snapshotter) snapshotter->Attach(&options);
  const auto start = std::chrono::steady_clock::now();
  const EpisodeResult result = RunEpisode(job.config, options);
  RunOutcome o;
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrintEpisodeSummary(out, job.config, result, o.wall_s);
  if (snapshotter) out << "  snapshots         " << snapshotter->Describe() << "\n";
  const std::string summary = ResultJson(result).dump(2) + "\n";
  if (!job.out_dir.empty()) {
    WriteFileAtomic(write_dir + "/summary.json", summary);
    // the manifest last: a directory with one holds the whole record of the run
    nlohmann::ordered_json manifest = Manifest(job.config, job.config_path, job.command_line);
    manifest["start"] = StartJson(result.start);
    WriteFileAtomic(write_dir + "/manifest.json", manifest.dump(2) + "\n");
    out << "  wrote             " << job.out_dir
        << "/{telemetry.csv, summary.json, manifest.json}\n";
  }
  o.code = result.status == EpisodeStatus::kOk ? kExitOk : kExitFailure;
  o.summary = summary;
  return o;
}

// FlyRun in the child process, its errors reported as the command line reports them
// (bench/cli/cli.cc), what it wrote encoded for the parent
std::string FlyRunInChild(const RunJob& job, const std::string& write_dir,
                          const EpisodeOptions& options) {
  std::ostringstream out;
  RunOutcome o;
  try {
    o = FlyRun(job, write_dir, options, out);
  } catch (const InputError& e) {
    o = RunOutcome{};
    o.err = std::string("error: ") + e.what() + "\n";
    o.code = kExitBadInput;
  } catch (const std::exception& e) {
    o = RunOutcome{};
    o.err = std::string("error: run: ") + e.what() + "\n";
    o.code = kExitFailure;
  }
  o.out = out.str();
  if (job.child_done) job.child_done();
  return EncodeChildOutput(o);
}

// The episode's process did not return (past its time limit, or it crashed): nothing of the
// run stays (the output directory keeps what it held), and the outcome's message says what
// happened.
RunOutcome ReportLostRun(const ChildEnd& end, const RunJob& job, double limit) {
  const std::string nothing =
      job.out_dir.empty() ? "" : "; nothing written to " + job.out_dir + " (it keeps what it held)";
  std::ostringstream err;
  if (end.timed_out) {
    err << "error: run: the episode did not finish within its time limit of " << FormatShort(limit)
        << " s of wall time (" << job.timeout_name << "; a controller that never returns?); stopped"
        << nothing << "\n";
  } else {
    err << "error: run: episode status crashed: the episode's process " << end.Describe()
        << " during the episode"
        << (end.from_outside ? "" : " (a fault of the controller under test, or of the bench)")
        << nothing << "\n";
  }
  RunOutcome o;
  o.code = kExitFailure;
  o.err = err.str();
  return o;
}

}  // namespace

RunOutcome FlyRunJob(const RunJob& job) {
  std::shared_ptr<const OutputDirLock> lock;
  std::unique_ptr<StagedOutputDir> staged;
  std::string write_dir;
  EpisodeOptions options;
  if (!job.out_dir.empty()) {
    lock = LockOutputDir(job.out_dir, OutputKind::kRun, "run");
    // the new record is written whole beside the directory and then takes its place, so
    // that a run that fails (a crash, a timeout, a full disk) leaves the earlier record
    staged = std::make_unique<StagedOutputDir>(lock, "run");
    write_dir = staged->path();
    options.telemetry_path = write_dir + "/telemetry.csv";  // named once the episode ends
  }
  // the episode, its summary and its files in a process of its own: the controller under
  // test may crash, exit or never return, and this process reports what happened
  const double limit = job.episode_timeout_s > 0.0
                           ? job.episode_timeout_s
                           : DefaultEpisodeTimeout(job.config.episode.duration);
  const ForkHooks& hooks = job.fork_hooks;
  if (hooks.before) hooks.before();
  ChildEnd end;
  try {
    end = RunInChild(
        [&]() {
          if (hooks.child) hooks.child();
          return FlyRunInChild(job, write_dir, options);
        },
        limit, "db-episode");
  } catch (...) {
    if (hooks.parent) hooks.parent();
    throw;
  }
  if (hooks.parent) hooks.parent();
  if (!end.returned) return ReportLostRun(end, job, limit);
  RunOutcome o = DecodeChildOutput(end.result);
  if (staged) {
    if (std::filesystem::exists(staged->path() + "/manifest.json")) {
      staged->Replace(RunFile);  // the whole record (the manifest is written last)
    } else {
      o.err += "run: nothing written to " + job.out_dir + " (it keeps what it held)\n";
    }
  }
  return o;
}

int RunCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  RunArgs r;
  if (!ParseRunArgs(args, out, &r)) return kExitOk;
  CheckEpisodeTimeout(r.episode_timeout);
  if (r.episode_timeout > 0.0) SetPluginLoadTimeLimit(r.episode_timeout);
  RunJob job;
  job.config = RunScenario(r);
  job.config_path = r.config_path;
  job.out_dir = r.out_dir;
  job.command_line = {"deltabench", "run"};
  job.command_line.insert(job.command_line.end(), args.begin(), args.end());
  job.episode_timeout_s = r.episode_timeout;
  job.snapshots = r.snapshots;
  const RunOutcome o = FlyRunJob(job);
  out << o.out;
  err << o.err;
  return o.code;
}

}  // namespace deltabench::bench
