#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bench/montecarlo/worker_pool.h"
#include "bench/scenario/scenario_config.h"
#include "bench/snapshot/snapshots.h"

/// One episode as `deltabench run` flies it, for the command and for the programs that embed
/// the bench (the Python module's run()): the output directory locked and of its kind, the
/// episode in a process of its own under a wall-clock limit, its files written there in the
/// command's order, and what happened reported as the command reports it.
namespace deltabench::bench {

/// What to fly and where.
struct RunJob {
  ScenarioConfig config;    ///< checked by the caller (CheckEpisode), every input error first
  std::string config_path;  ///< for the manifest
  std::string out_dir;      ///< "": fly only, no files
  std::vector<std::string> command_line;  ///< the manifest's
  double episode_timeout_s{0.0};          ///< wall-clock limit [s]; 0: DefaultEpisodeTimeout
  /// How messages name the limit ("--episode-timeout"; the Python module: its argument).
  std::string timeout_name{"--episode-timeout"};
  SnapshotArgs snapshots;  ///< --snapshot-at (checked by the caller)
  /// Around the fork of the episode's process: `before` right before it, `child` first
  /// thing in the child, `parent` once the child has ended (all optional).
  ForkHooks fork_hooks;
  /// Called in the episode's process once the episode and its files are done, before its
  /// result goes back (e.g. to flush an embedding program's own output buffers).
  std::function<void()> child_done;
};

/// How it went.
struct RunOutcome {
  int code{1};      ///< the command's exit code (0 ok, 1 failed, 2 bad input)
  std::string out;  ///< what the command prints on stdout (the episode's summary)
  std::string err;  ///< what it prints on stderr ("error: run: ..." when it failed)
  /// The episode flew and came back: `summary` is summary.json's text (also without files).
  bool flew{false};
  std::string summary;
  double wall_s{0.0};  ///< wall time of the episode in its process [s]
};

/// Locks `job.out_dir` for a run (LockOutputDir: InputError when it is in use or holds
/// another command's outputs), flies the episode in a process of its own (RunInChild, at most
/// the time limit) and writes telemetry.csv, summary.json and manifest.json (with its `start`
/// record) into the directory's staging directory, which then takes the directory's place
/// whole (StagedOutputDir, bench/io/output_dir.h). A crash, exit or time-out of that process,
/// or a file that cannot be written, leaves the directory as it was (an earlier run's record
/// whole) and is `code` 1 with the command's message.
RunOutcome FlyRunJob(const RunJob& job);

}  // namespace deltabench::bench
