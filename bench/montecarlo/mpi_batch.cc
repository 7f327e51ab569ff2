#include "bench/montecarlo/mpi_batch.h"

#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <cstring>
#include <string>

#include "bench/io/errors.h"

#ifdef DELTABENCH_HAVE_MPI
#include <mpi.h>
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "bench/io/atomic_file.h"
#endif

namespace deltabench::bench {

namespace {
// the launchers' rank-count variables (Open MPI, PMI, PMIx)
constexpr std::array<const char*, 3> kSizeVariables = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE",
                                                       "PMIX_SIZE"};
}  // namespace

bool LaunchedByMpi() {
  return std::any_of(kSizeVariables.begin(), kSizeVariables.end(),
                     [](const char* name) { return std::getenv(name) != nullptr; });
}

void PrintRankTimes(const std::vector<MpiRankTime>& ranks, std::ostream& err) {
  double lo = 0.0;
  double hi = 0.0;
  double sum = 0.0;
  char line[160];
  for (std::size_t k = 0; k < ranks.size(); ++k) {
    const MpiRankTime& r = ranks[k];
    std::snprintf(line, sizeof line, "rank %d: %lld episodes, busy %.2f s\n", r.rank,
                  static_cast<long long>(r.episodes), r.busy_s);
    err << line;
    lo = k == 0 ? r.busy_s : std::min(lo, r.busy_s);
    hi = k == 0 ? r.busy_s : std::max(hi, r.busy_s);
    sum += r.busy_s;
  }
  if (ranks.empty()) return;
  std::snprintf(line, sizeof line,
                "busy time over %zu ranks: min %.2f s, mean %.2f s, max %.2f s, spread (max - min) / max %.1f %%\n",
                ranks.size(), lo, sum / static_cast<double>(ranks.size()), hi,
                hi > 0.0 ? 100.0 * (hi - lo) / hi : 0.0);
  err << line;
}

int MpiLaunchRanks() {
  for (const char* name : kSizeVariables) {
    const char* v = std::getenv(name);
    if (v != nullptr && std::atoi(v) > 0) return std::atoi(v);
  }
  return 1;
}

int MpiLaunchRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}) {
    const char* v = std::getenv(name);
    if (v != nullptr) return std::max(0, std::atoi(v));
  }
  return 0;
}

#ifndef DELTABENCH_HAVE_MPI

bool HaveMpi() { return false; }

MpiBatchResult RunBatchesMpi(std::vector<BatchCell>& cells, const BatchOptions& options) {
  if (MpiLaunchRanks() > 1) {
    throw InputError(
        "launched by mpirun with " + std::to_string(MpiLaunchRanks()) +
        " ranks, but this deltabench was built without MPI (install libopenmpi-dev and "
        "reconfigure), so the ranks cannot share the batch; run one process per node with "
        "--shard K/N and `deltabench merge` instead");
  }
  MpiBatchResult r;
  r.root = true;
  r.report = RunBatches(cells, options);
  return r;
}

#else  // DELTABENCH_HAVE_MPI

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kTagTask = 1;  // 0 -> rank: int64[2] cell, index
constexpr int kTagStop = 2;  // 0 -> rank: no more tasks (empty)
constexpr int kTagRow = 3;   // rank -> 0: the row (chars)
constexpr int kTagBusy = 4;  // rank -> 0: double[2] busy seconds, episodes

void Nap() { std::this_thread::sleep_for(std::chrono::microseconds(500)); }

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ------------------------------------------------ SIGTERM on rank 0: what was in flight

char g_held_text[2][16384];
std::atomic<int> g_held_slot{-1};

extern "C" void OnTerm(int sig) {
  const int slot = g_held_slot.load();
  if (slot >= 0) {
    const char* text = g_held_text[slot];
    const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
    (void)ignored;
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// ------------------------------------------------ a worker rank

// Waits (napping) for the next message from rank 0.
MPI_Status AwaitRoot() {
  MPI_Status status;
  int flag = 0;
  while (true) {
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) return status;
    Nap();
  }
}

// Runs the tasks rank 0 sends until it says stop, then sends it the busy time.
void ServeRoot(const std::vector<BatchCell>& cells, const BatchOptions& options) {
  double busy = 0.0;
  double episodes = 0.0;
  while (true) {
    const MPI_Status status = AwaitRoot();
    if (status.MPI_TAG == kTagStop) {
      MPI_Recv(nullptr, 0, MPI_CHAR, 0, kTagStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      break;
    }
    std::int64_t task[2];
    MPI_Recv(task, 2, MPI_INT64_T, 0, kTagTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const auto t0 = Clock::now();
    const std::string row =
        RunBatchTask(cells, options, {static_cast<std::size_t>(task[0]), task[1]});
    busy += Since(t0);
    episodes += 1.0;
    MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, kTagRow, MPI_COMM_WORLD);
  }
  const double times[2] = {busy, episodes};
  MPI_Send(times, 2, MPI_DOUBLE, 0, kTagBusy, MPI_COMM_WORLD);
}

// ------------------------------------------------ rank 0

// Every rank's busy seconds and episodes, by rank.
struct RankTimes {
  explicit RankTimes(int size)
      : busy(static_cast<std::size_t>(size), 0.0), counts(static_cast<std::size_t>(size), 0) {}
  std::vector<double> busy;
  std::vector<std::int64_t> counts;
};

// Tells every worker rank to stop and waits for the busy time each sends back.
void StopWorkers(int size, RankTimes& times) {
  for (int r = 1; r < size; ++r) MPI_Send(nullptr, 0, MPI_CHAR, r, kTagStop, MPI_COMM_WORLD);
  for (int left = size - 1; left > 0;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagBusy, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      Nap();
      continue;
    }
    double t[2];
    MPI_Recv(t, 2, MPI_DOUBLE, status.MPI_SOURCE, kTagBusy, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    times.busy[static_cast<std::size_t>(status.MPI_SOURCE)] = t[0];
    times.counts[static_cast<std::size_t>(status.MPI_SOURCE)] = static_cast<std::int64_t>(t[1]);
    --left;
  }
}

// Rank 0's executor: hands the tasks out one at a time to the worker ranks and to a thread
// of rank 0 (which makes no MPI call), records the rows as they come back, and keeps the
// list of the episodes in flight for SIGTERM and the file a resumed run reads.
class RootExecutor {
 public:
  RootExecutor(bool several_cells, int size, const std::string& held_file, RankTimes& times)
      : several_cells_(several_cells), size_(size), held_file_(held_file), times_(times) {}

  void Run(const std::vector<BatchTask>& tasks, const TaskRun& run, const TaskRecord& record) {
    pending_.assign(tasks.begin(), tasks.end());
    held_.assign(static_cast<std::size_t>(size_), std::nullopt);
    StartLocal(run);
    last_file_ = Clock::now() - std::chrono::seconds(10);
    try {
      while (true) {
        if (HandOut()) Publish();
        const bool remote = ReceiveRows(record);
        const bool local = TakeLocalRow(record);
        if (!InFlight()) break;
        if (!remote && !local) Nap();
      }
    } catch (...) {
      StopLocal();
      throw;
    }
    StopLocal();
    g_held_slot.store(-1);
    std::error_code ec;
    if (!held_file_.empty()) fs::remove(held_file_, ec);
  }

 private:
  // rank 0's own episodes, on a thread that never takes SIGTERM (the main thread does)
  void StartLocal(const TaskRun& run) {
    sigset_t block;
    sigset_t old_mask;
    sigemptyset(&block);
    sigaddset(&block, SIGTERM);
    ::pthread_sigmask(SIG_BLOCK, &block, &old_mask);
    local_ = std::thread([this, &run]() { LocalLoop(run); });
    ::pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  }

  void LocalLoop(const TaskRun& run) {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [&]() { return quit_ || local_task_.has_value(); });
      if (local_task_) {
        const BatchTask t = *local_task_;
        lock.unlock();
        const auto t0 = Clock::now();
        std::string row = run(t);
        const double dt = Since(t0);
        lock.lock();
        times_.busy[0] += dt;
        ++times_.counts[0];
        local_task_.reset();
        local_row_ = std::move(row);
        continue;
      }
      if (quit_) return;
    }
  }

  void StopLocal() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    wake_.notify_one();
    local_.join();
  }

  // A task to every idle rank, rank 0's thread included; whether any was handed out.
  bool HandOut() {
    bool changed = false;
    for (int r = 1; r < size_ && !pending_.empty(); ++r) {
      if (held_[static_cast<std::size_t>(r)]) continue;
      const BatchTask t = pending_.front();
      pending_.pop_front();
      const std::int64_t msg[2] = {static_cast<std::int64_t>(t.cell), t.index};
      MPI_Send(msg, 2, MPI_INT64_T, r, kTagTask, MPI_COMM_WORLD);
      held_[static_cast<std::size_t>(r)] = t;
      changed = true;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!held_[0] && !pending_.empty()) {
      held_[0] = pending_.front();
      pending_.pop_front();
      local_task_ = held_[0];
      wake_.notify_one();
      changed = true;
    }
    return changed;
  }

  // The episodes in flight: the message SIGTERM prints always, the file at most once a
  // second (shared cluster file systems).
  void Publish() {
    std::string text;
    for (int r = 0; r < size_; ++r) {
      const auto& h = held_[static_cast<std::size_t>(r)];
      if (!h) continue;
      text += "rank " + std::to_string(r) + ": " +
              (several_cells_ ? "cell " + std::to_string(h->cell) + " " : std::string()) +
              "episode " + std::to_string(h->index) + "\n";
    }
    const int slot = g_held_slot.load() == 0 ? 1 : 0;
    std::string message =
        "deltabench batch: stopped with episodes in flight (finish with --resume):\n" + text;
    std::snprintf(g_held_text[slot], sizeof g_held_text[slot], "%s", message.c_str());
    g_held_slot.store(slot);
    if (!held_file_.empty() && Since(last_file_) >= 1.0) {
      WriteFileAtomic(held_file_, text);
      last_file_ = Clock::now();
    }
  }

  // Records every row the worker ranks have sent; whether there was one.
  bool ReceiveRows(const TaskRecord& record) {
    bool progress = false;
    while (true) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagRow, MPI_COMM_WORLD, &flag, &status);
      if (!flag) break;
      int length = 0;
      MPI_Get_count(&status, MPI_CHAR, &length);
      std::string row(static_cast<std::size_t>(length), '\0');
      MPI_Recv(row.data(), length, MPI_CHAR, status.MPI_SOURCE, kTagRow, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      auto& h = held_[static_cast<std::size_t>(status.MPI_SOURCE)];
      record(*h, row);
      h.reset();
      progress = true;
    }
    return progress;
  }

  // Records the row of rank 0's thread if it has finished one; whether it had.
  bool TakeLocalRow(const TaskRecord& record) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!local_row_) return false;
    const std::string row = std::move(*local_row_);
    local_row_.reset();
    const BatchTask t = *held_[0];
    held_[0].reset();
    lock.unlock();
    record(t, row);
    return true;
  }

  [[nodiscard]] bool InFlight() const {
    bool busy_any = !pending_.empty();
    for (const auto& h : held_) busy_any = busy_any || h.has_value();
    return busy_any;
  }

  const bool several_cells_;
  const int size_;
  const std::string& held_file_;
  RankTimes& times_;
  std::deque<BatchTask> pending_;
  std::vector<std::optional<BatchTask>> held_;
  Clock::time_point last_file_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<BatchTask> local_task_;
  std::optional<std::string> local_row_;
  bool quit_{false};
  std::thread local_;
};

// Says which episodes the run that --resume finishes left unfinished.
void ReportUnfinished(const BatchOptions& options, const std::string& held_file) {
  if (options.resume && !held_file.empty() && fs::exists(held_file)) {
    std::fprintf(stderr, "resuming; the previous run ended with these episodes unfinished:\n%s",
                 ReadFileText(held_file).c_str());
  }
}

// Installs OnTerm for SIGTERM; returns the handler it replaces.
struct sigaction InstallTermHandler() {
  struct sigaction term {};
  struct sigaction previous {};
  term.sa_handler = OnTerm;
  sigemptyset(&term.sa_mask);
  ::sigaction(SIGTERM, &term, &previous);
  return previous;
}

}  // namespace

bool HaveMpi() { return true; }

MpiBatchResult RunBatchesMpi(std::vector<BatchCell>& cells, const BatchOptions& options) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MpiBatchResult result;
  result.root = rank == 0;
  if (rank != 0) {
    ServeRoot(cells, options);
    MPI_Finalize();
    return result;
  }

  const std::string held_file =
      cells.empty() ? std::string() : cells[0].out_dir + "/mpi_in_flight.txt";
  ReportUnfinished(options, held_file);
  const struct sigaction previous = InstallTermHandler();
  RankTimes times(size);
  BatchOptions o = options;
  o.jobs = size;
  o.executor = [&](const std::vector<BatchTask>& tasks, const TaskRun& run,
                   const TaskRecord& record) {
    RootExecutor(cells.size() > 1, size, held_file, times).Run(tasks, run, record);
  };
  try {
    result.report = RunBatches(cells, o);
  } catch (...) {
    g_held_slot.store(-1);
    ::sigaction(SIGTERM, &previous, nullptr);
    StopWorkers(size, times);
    MPI_Finalize();
    throw;
  }
  ::sigaction(SIGTERM, &previous, nullptr);
  StopWorkers(size, times);
  for (int r = 0; r < size; ++r) {
    result.ranks.push_back(
        {r, times.counts[static_cast<std::size_t>(r)], times.busy[static_cast<std::size_t>(r)]});
  }
  MPI_Finalize();
  return result;
}

#endif  // DELTABENCH_HAVE_MPI

}  // namespace deltabench::bench
