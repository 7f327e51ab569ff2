#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/io/csv.h"
#include "bench/montecarlo/randomize.h"
#include "bench/montecarlo/batch_summary.h"
#include "bench/montecarlo/episode_table.h"
#include "bench/montecarlo/stats.h"
#include "bench/montecarlo/worker_pool.h"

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
/// status "crashed" with the signal as reason; a replacement worker takes over.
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
};

/// Runs `tasks` (in any order, anywhere): `run` computes a task's CSV row in the calling
/// process (never throws), `record` stores a finished row; call `record` from the thread
/// that called the executor, once per task.
using BatchExecutor = std::function<void(const std::vector<BatchTask>& tasks, const TaskRun& run,
                                         const TaskRecord& record)>;

struct BatchOptions {
  std::int64_t episodes{0};  ///< episodes per cell, >= 1
  int jobs{0};               ///< worker processes; 0: every core this process may use
  std::uint64_t seed{1};     ///< master seed: episode i has seed EpisodeSeed(seed, i)
  bool resume{false};        ///< continue the batches found in the cells' directories
  TelemetryPolicy telemetry;
  std::ostream* progress{nullptr};  ///< done/total, rate and ETA while running (or null)
  std::vector<std::string> command_line;  ///< for the manifests
  /// Test hook: called in the worker process right before episode `index` of cell
  /// `cell` runs (e.g. to raise a signal and check that the batch survives it).
  std::function<void(std::size_t cell, std::int64_t index)> before_episode;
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
};

struct BatchReport {
  std::vector<CellReport> cells;
  double wall_s{0.0};
  int jobs{0};  ///< workers used
};

/// Runs every episode of every cell on the worker pool and writes, per cell:
/// episodes.csv (index, seed, drawn parameters, metrics, status, reason; sorted by
/// index), summary.json, summary.md, manifest.json and the telemetry kept by the policy.
/// All input is checked before anything is written: throws InputError for episodes < 1,
/// jobs < 0, an output directory that cannot be created or written, an existing batch
/// without `resume`, or (with `resume`) a batch whose manifest describes another config,
/// seed or episode count. Throws std::runtime_error when a worker cannot be started.
BatchReport RunBatches(std::vector<BatchCell>& cells, const BatchOptions& options);

/// The CSV row of one task, computed in this process without touching the output files
/// other than the task's telemetry (what an executor's remote side runs). Never throws: a
/// failure is an "error" row.
std::string RunBatchTask(const std::vector<BatchCell>& cells, const BatchOptions& options,
                         const BatchTask& task);


}  // namespace deltabench::bench
