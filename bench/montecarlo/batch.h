#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/io/csv.h"
#include "bench/io/output_dir.h"
#include "bench/montecarlo/batch_summary.h"
#include "bench/montecarlo/design.h"
#include "bench/montecarlo/episode_table.h"
#include "bench/montecarlo/randomize.h"
#include "bench/montecarlo/worker_pool.h"
#include "bench/stats/stats.h"

/// Monte Carlo batches: N seeded episodes of a scenario on J worker processes.
///
/// Worker mechanism. A batch is a deterministic list of tasks (cell, episode index); the
/// result of a task is a pure function of (cell config, master seed, index), serialised
/// as one CSV row that carries its index. Workers are forked copies of the current
/// process (Bullet keeps process-wide globals, so never threads); the parent hands out
/// task indices one at a time over a pipe and streams the rows back over another,
/// appending each to the cell's episodes.csv (flushed) as it arrives. When the batch
/// ends, each episodes.csv is rewritten sorted by index, so its bytes depend on neither
/// the number of workers nor the order of completion; a later shard / MPI-rank runner
/// selects its tasks by index (index mod ranks) and merges rows by index the same way.
///
/// A worker that dies (a signal, e.g. SIGSEGV in an episode) gives its episode the
/// status "crashed" with the signal as reason, or "killed" when the signal came from
/// outside (SIGKILL: the OOM killer); one past its time limit is killed and its episode
/// gets "timeout"; a replacement worker takes over. Rows of the bench's or the machine's
/// failures ("killed", "bench_error", IsBenchStatus) are not results: the batch stays
/// incomplete (no summary, manifest batch.complete false) and `--resume` runs them again.
///
/// Kill points. The files of a cell are written in this order, each durably
/// (bench/io/atomic_file.h): manifest.json (complete: false), episodes.csv (the header and
/// the rows kept), the rows as they arrive (appended), then at the end episodes.csv sorted,
/// summary.json, summary.md and manifest.json (complete: true). A command killed anywhere
/// leaves a directory that the same command with --resume finishes, byte-identical to an
/// uninterrupted run; a directory holding only the start of this batch (a manifest, no
/// row) is also started again by the plain command.
namespace deltabench::bench {

/// Which episodes keep a telemetry time series (DIR/telemetry/NNNNNN.csv).
struct TelemetryPolicy {
  enum class Mode { kNone, kFailed, kAll, kFirst };
  Mode mode{Mode::kNone};
  std::int64_t first{0};  ///< kFirst: episodes with index < first
  /// True when episode `index` may need a telemetry file (before it ran).
  [[nodiscard]] bool MayKeep(std::int64_t index) const;
  /// True when episode `index` with outcome `ok` keeps its telemetry file.
  [[nodiscard]] bool Keep(std::int64_t index, bool ok) const;
  /// As --telemetry takes it: "none", "failed", "all" or "first:K" (part of a batch's
  /// identity).
  [[nodiscard]] std::string Text() const;
};

/// Parses "none", "failed", "all" or "first:K" (K >= 1). Throws InputError.
TelemetryPolicy ParseTelemetryPolicy(const std::string& text);

/// One batch: a scenario with its randomisation and the directory its outputs go to.
struct BatchCell {
  BatchScenario scenario;
  std::string out_dir;
  std::string config_path;  ///< for the manifest
  /// Sweep coordinates of this cell ("payload.mass" -> "0.2"), for the manifest and
  /// tables; empty for a plain batch.
  std::vector<std::pair<std::string, std::string>> labels;
  /// An experiment design (bench/montecarlo/design.h): episode i flies its row i (its keys'
  /// values, its seed) and the batch has as many episodes as the design has rows
  /// (BatchOptions::episodes must equal it); the design's keys come first among the drawn
  /// columns of episodes.csv, before the randomised keys. Null: episode i has seed
  /// EpisodeSeed(master seed, i) and only the randomised keys.
  std::shared_ptr<const EpisodeDesign> design;
};

/// Runs `tasks` (in any order, anywhere): `run` computes a task's CSV row in the calling
/// process (never throws), `record` stores a finished row; call `record` from the thread
/// that called the executor, once per task.
using BatchExecutor = std::function<void(const std::vector<BatchTask>& tasks, const TaskRun& run,
                                         const TaskRecord& record)>;

/// The most episodes a batch may have, and the most one invocation may run (cells x the
/// episodes of its shard): the task list and the episode table are held in memory.
inline constexpr std::int64_t kMaxEpisodes = 1000000000;
inline constexpr std::int64_t kMaxTasks = 10000000;

/// The default wall-clock limit of an episode of `duration` simulated seconds [s]: twenty
/// times its duration (an episode flying at 1/20 of real time; Release builds fly the
/// shipped scenarios 30 to 1600 times faster than real time), at least 60 s.
double DefaultEpisodeTimeout(double duration);

struct BatchOptions {
  std::int64_t episodes{0};  ///< episodes per cell, >= 1
  int jobs{0};               ///< worker processes; 0: every core this process may use
  std::uint64_t seed{1};     ///< master seed: episode i has seed EpisodeSeed(seed, i)
  bool resume{false};        ///< continue the batches found in the cells' directories
  /// With resume: also run again the episodes whose recorded outcome is a failed flight
  /// (every status but "ok"); without it only the bench's failures (IsBenchStatus) are.
  bool retry_failed{false};
  /// Wall-clock limit per episode [s] on the forked workers; 0: DefaultEpisodeTimeout of
  /// the episode's duration. An episode past it is killed and recorded as "timeout".
  double episode_timeout_s{0.0};
  TelemetryPolicy telemetry;
  std::ostream* progress{nullptr};  ///< done/total, rate and ETA while running (or null)
  std::vector<std::string> command_line;  ///< for the manifests
  /// Test hook: called in the worker process right before episode `index` of cell
  /// `cell` runs (e.g. to raise a signal and check that the batch survives it).
  std::function<void(std::size_t cell, std::int64_t index)> before_episode;
  /// Called once every cell is locked and checked, before the batch writes anything (a
  /// sweep writes its manifest there, so that an input error leaves its directory as it was).
  std::function<void()> before_writing;
  /// Shard `shard_index` (0-based) of `shard_count` (bench/shard.h): when shard_count >= 1,
  /// only the episodes with index % shard_count == shard_index run, episodes.csv holds
  /// just their rows, the manifest records the shard and no summary is written
  /// (`deltabench merge` writes it). 0: a whole batch.
  std::int64_t shard_index{0};
  std::int64_t shard_count{0};
  /// Runs the pending tasks elsewhere than on forked workers (MPI ranks, bench/mpi_batch.h);
  /// empty: the worker processes.
  BatchExecutor executor;
  /// Called around each fork of a worker process (bench/montecarlo/worker_pool.h).
  ForkHooks fork_hooks;
  /// The controller flown where a cell's controller.name is "external" (RunCells gives it
  /// to every cell it builds; a cell built by the caller carries its own). Null: none.
  std::shared_ptr<const ExternalControllerSource> external_controller;
};

/// Outcome of RunBatches, per cell.
struct CellReport {
  std::int64_t episodes{0};  ///< rows in the final episodes.csv (= options.episodes)
  std::int64_t ran{0};       ///< episodes run by this invocation (the rest were resumed)
  std::int64_t failed{0};    ///< rows whose status is not "ok"
  /// Rows of the bench's or the machine's failures (IsBenchStatus): while there are any the
  /// cell is incomplete (no summary; --resume runs them again).
  std::int64_t lost{0};
  std::string lost_statuses;  ///< "killed 1, bench_error 2"
  std::string first_lost;     ///< "episode 4: REASON" of the first lost row
};

struct BatchReport {
  std::vector<CellReport> cells;
  double wall_s{0.0};
  int jobs{0};  ///< workers used
  /// The cells' directory locks, held as long as the report lives (a command keeps them
  /// while it writes what follows the batch, e.g. snapshots).
  std::vector<std::shared_ptr<const OutputDirLock>> locks;
  /// The sum of the cells' `lost`.
  [[nodiscard]] std::int64_t lost() const;
};

/// "DIR: 2 of 20 episodes were lost to the bench or the machine (killed 1, bench_error 1;
/// episode 4: REASON), so the batch has no summary yet: run the same command with --resume
/// to fly them again", one line per incomplete cell ("" when none).
std::string LostEpisodesText(const std::vector<BatchCell>& cells, const BatchReport& report);

/// Runs every episode of every cell on the worker pool and writes, per cell:
/// episodes.csv (index, seed, drawn parameters, metrics, status, reason; sorted by
/// index), summary.json, summary.md, manifest.json and the telemetry kept by the policy.
/// All input is checked before anything is written: throws InputError for episodes outside
/// [1, kMaxEpisodes] or more than kMaxTasks to run, jobs < 0, an output directory that
/// cannot be created or written, is in use by another process or holds outputs of another
/// kind (bench/io/output_dir.h), an existing batch with recorded episodes without `resume`,
/// or a batch whose manifest describes another config, plug-in, seed or episode count.
/// Throws OutputError when an output cannot be written, std::runtime_error when a worker
/// cannot be started.
BatchReport RunBatches(std::vector<BatchCell>& cells, const BatchOptions& options);

/// The CSV row of one task, computed in this process without touching the output files
/// other than the task's telemetry (what an executor's remote side runs). Never throws: a
/// failure is an "error" row, or "bench_error" when an output could not be written or
/// memory ran out.
std::string RunBatchTask(const std::vector<BatchCell>& cells, const BatchOptions& options,
                         const BatchTask& task);


}  // namespace deltabench::bench
