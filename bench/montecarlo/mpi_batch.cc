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
    // ------------------------------------------------ a worker rank
    double busy = 0.0;
    double episodes = 0.0;
    while (true) {
      MPI_Status status;
      int flag = 0;
      while (true) {
        MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
        if (flag) break;
        Nap();
      }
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
    MPI_Finalize();
    return result;
  }

  // ------------------------------------------------ rank 0
  const std::string held_file = cells.empty() ? std::string() : cells[0].out_dir + "/mpi_in_flight.txt";
  if (options.resume && !held_file.empty() && fs::exists(held_file)) {
    std::fprintf(stderr, "resuming; the previous run ended with these episodes unfinished:\n%s",
                 ReadFileText(held_file).c_str());
  }
  struct sigaction term {};
  struct sigaction previous {};
  term.sa_handler = OnTerm;
  sigemptyset(&term.sa_mask);
  ::sigaction(SIGTERM, &term, &previous);

  std::vector<double> busy(static_cast<std::size_t>(size), 0.0);
  std::vector<std::int64_t> counts(static_cast<std::size_t>(size), 0);
  bool stopped = false;
  auto stop_all = [&]() {
    if (stopped) return;
    stopped = true;
    for (int r = 1; r < size; ++r) MPI_Send(nullptr, 0, MPI_CHAR, r, kTagStop, MPI_COMM_WORLD);
    for (int left = size - 1; left > 0;) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagBusy, MPI_COMM_WORLD, &flag, &status);
      if (!flag) {
        Nap();
        continue;
      }
      double times[2];
      MPI_Recv(times, 2, MPI_DOUBLE, status.MPI_SOURCE, kTagBusy, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      busy[static_cast<std::size_t>(status.MPI_SOURCE)] = times[0];
      counts[static_cast<std::size_t>(status.MPI_SOURCE)] = static_cast<std::int64_t>(times[1]);
      --left;
    }
  };

  BatchOptions o = options;
  o.jobs = size;
  o.executor = [&](const std::vector<BatchTask>& tasks,
                   const std::function<std::string(const BatchTask&)>& run,
                   const std::function<void(const BatchTask&, const std::string&)>& record) {
    std::deque<BatchTask> pending(tasks.begin(), tasks.end());
    std::vector<std::optional<BatchTask>> held(static_cast<std::size_t>(size));

    // rank 0's own episodes, on a thread that makes no MPI call
    std::mutex mutex;
    std::condition_variable wake;
    std::optional<BatchTask> local_task;
    std::optional<std::string> local_row;
    bool quit = false;
    sigset_t block;
    sigset_t old_mask;
    sigemptyset(&block);
    sigaddset(&block, SIGTERM);
    ::pthread_sigmask(SIG_BLOCK, &block, &old_mask);  // SIGTERM goes to the main thread
    std::thread local([&]() {
      std::unique_lock<std::mutex> lock(mutex);
      while (true) {
        wake.wait(lock, [&]() { return quit || local_task.has_value(); });
        if (local_task) {
          const BatchTask t = *local_task;
          lock.unlock();
          const auto t0 = Clock::now();
          std::string row = run(t);
          const double dt = Since(t0);
          lock.lock();
          busy[0] += dt;
          ++counts[0];
          local_task.reset();
          local_row = std::move(row);
          continue;
        }
        if (quit) return;
      }
    });
    ::pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);

    auto last_file = Clock::now() - std::chrono::seconds(10);
    auto publish = [&]() {
      std::string text;
      for (int r = 0; r < size; ++r) {
        const auto& h = held[static_cast<std::size_t>(r)];
        if (!h) continue;
        text += "rank " + std::to_string(r) + ": " +
                (cells.size() > 1 ? "cell " + std::to_string(h->cell) + " " : std::string()) +
                "episode " + std::to_string(h->index) + "\n";
      }
      const int slot = g_held_slot.load() == 0 ? 1 : 0;
      std::string message = "deltabench batch: stopped with episodes in flight (finish with --resume):\n" + text;
      std::snprintf(g_held_text[slot], sizeof g_held_text[slot], "%s", message.c_str());
      g_held_slot.store(slot);
      // the file at most once a second (shared cluster file systems), the message always
      if (!held_file.empty() && Since(last_file) >= 1.0) {
        WriteFileAtomic(held_file, text);
        last_file = Clock::now();
      }
    };

    try {
      while (true) {
        bool changed = false;
        for (int r = 1; r < size && !pending.empty(); ++r) {
          if (held[static_cast<std::size_t>(r)]) continue;
          const BatchTask t = pending.front();
          pending.pop_front();
          const std::int64_t msg[2] = {static_cast<std::int64_t>(t.cell), t.index};
          MPI_Send(msg, 2, MPI_INT64_T, r, kTagTask, MPI_COMM_WORLD);
          held[static_cast<std::size_t>(r)] = t;
          changed = true;
        }
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (!held[0] && !pending.empty()) {
            held[0] = pending.front();
            pending.pop_front();
            local_task = held[0];
            wake.notify_one();
            changed = true;
          }
        }
        if (changed) publish();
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
          auto& h = held[static_cast<std::size_t>(status.MPI_SOURCE)];
          record(*h, row);
          h.reset();
          progress = true;
        }
        {
          std::unique_lock<std::mutex> lock(mutex);
          if (local_row) {
            const std::string row = std::move(*local_row);
            local_row.reset();
            const BatchTask t = *held[0];
            held[0].reset();
            lock.unlock();
            record(t, row);
            progress = true;
          }
        }
        bool busy_any = !pending.empty();
        for (const auto& h : held) busy_any = busy_any || h.has_value();
        if (!busy_any) break;
        if (!progress) Nap();
      }
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        quit = true;
      }
      wake.notify_one();
      local.join();
      throw;
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      quit = true;
    }
    wake.notify_one();
    local.join();
    g_held_slot.store(-1);
    std::error_code ec;
    if (!held_file.empty()) fs::remove(held_file, ec);
  };

  try {
    result.report = RunBatches(cells, o);
  } catch (...) {
    g_held_slot.store(-1);
    ::sigaction(SIGTERM, &previous, nullptr);
    stop_all();
    MPI_Finalize();
    throw;
  }
  ::sigaction(SIGTERM, &previous, nullptr);
  stop_all();
  for (int r = 0; r < size; ++r) {
    result.ranks.push_back({r, counts[static_cast<std::size_t>(r)], busy[static_cast<std::size_t>(r)]});
  }
  MPI_Finalize();
  return result;
}

#endif  // DELTABENCH_HAVE_MPI

}  // namespace deltabench::bench
