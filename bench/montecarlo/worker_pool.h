#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

/// Worker processes for the tasks of a batch. Workers are forked copies of the current
/// process (Bullet keeps process-wide globals, so never threads); the parent hands out one
/// task at a time over a pipe and reads each result (one line of text) back over another,
/// so a fast worker takes more tasks than a slow one. A worker that dies during a task (a
/// signal such as SIGSEGV or SIGKILL, an exit) gives that task the result
/// `ended(task, how)`, and a replacement worker takes over the remaining tasks. A watchdog
/// in the parent's poll loop (250 ms ticks) kills a worker whose task has run past its time
/// limit (SIGKILL) and gives the task `ended(task, how)` with how.timed_out. Workers die
/// with the parent (PR_SET_PDEATHSIG), so a killed batch leaves no orphans.
namespace deltabench::bench {

/// One episode of one cell of a batch.
struct BatchTask {
  std::size_t cell{0};
  std::int64_t index{0};
};

/// The result of a task as one line (no '\n'); computed in the worker, never throws.
using TaskRun = std::function<std::string(const BatchTask&)>;
/// Stores a finished task's result; called in the parent, once per task, in the order the
/// results arrive.
using TaskRecord = std::function<void(const BatchTask&, const std::string& result)>;

/// Called around each fork of a worker (all optional): `before` in the parent right before
/// fork(), then `parent` in the parent or `child` in the new worker right after it. For a
/// program that embeds the bench and keeps its own process-wide state (the Python module
/// takes the interpreter's lock and runs its fork handlers there).
struct ForkHooks {
  std::function<void()> before;
  std::function<void()> parent;
  std::function<void()> child;
};

/// How a worker ended during a task.
struct WorkerEnd {
  /// The watchdog killed it: the task ran past its time limit.
  bool timed_out{false};
  /// It was killed by a signal that its own code does not raise (SIGKILL, SIGTERM, ...:
  /// the OOM killer, a user, a scheduler), not by a fault of its own (SIGSEGV, SIGBUS,
  /// SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS) nor by an exit.
  bool from_outside{false};
  /// "worker process killed by signal 9 (Killed) during the episode", ...
  std::string reason;
};

struct WorkerPoolOptions {
  int jobs{1};                       ///< worker processes (at least 1)
  std::ostream* progress{nullptr};   ///< done/total, rate, ETA and failures (or null)
  /// Descriptors of the parent's that a worker closes right after the fork (e.g. its
  /// output files and locks).
  std::vector<int> parent_only_fds;
  /// The result of a task whose worker died or was killed by the watchdog.
  std::function<std::string(const BatchTask&, const WorkerEnd& how)> ended;
  /// The wall-clock limit of a task [s] (null, or <= 0: none).
  std::function<double(const BatchTask&)> time_limit_s;
  /// Whether a result is a failed flight (counted in the progress line); null: none is.
  std::function<bool(const std::string& result)> failed;
  ForkHooks fork_hooks;
};

/// Runs `tasks` on the workers: `run` in a worker, `record` in the parent. Returns when
/// every task has a result. Throws std::runtime_error when a worker cannot be started.
void RunOnWorkers(const std::vector<BatchTask>& tasks, const WorkerPoolOptions& options,
                  const TaskRun& run, const TaskRecord& record);

/// Writes all of `text` to `fd` (retrying short writes and EINTR). Throws
/// std::runtime_error on an error.
void WriteAll(int fd, const std::string& text);

/// The number of cores this process may run on (at least 1).
int AvailableCores();

}  // namespace deltabench::bench
