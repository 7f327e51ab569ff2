// Batch figures of the speed targets (docs/performance.md, target 4): the throughput of two
// worker processes against one, and the peak memory of a batch against its episode count.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/montecarlo/batch.h"
#include "bench/perf/perf_support.h"
#include "bench/montecarlo/randomize.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using perf::Median;

// one batch of `episodes` in a fresh directory; wall-clock seconds
double BatchSeconds(const std::vector<std::string>& sets, std::int64_t episodes, int jobs) {
  const fs::path dir = fs::temp_directory_path() / ("deltabench_perf_batch_" +
                                                    std::to_string(::getpid()));
  fs::remove_all(dir);
  BatchCell cell;
  cell.scenario = LoadBatchScenario("configs/hover_arm_payload.ini", sets,
                                    {"payload.mass=uniform(0,0.4)"});
  cell.out_dir = dir.string();
  BatchOptions options;
  options.episodes = episodes;
  options.jobs = jobs;
  std::vector<BatchCell> cells = {cell};
  const auto start = Clock::now();
  RunBatches(cells, options);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  fs::remove_all(dir);
  return seconds;
}

// Peak resident memory [kB] of a batch of `episodes` short episodes on 2 workers, run in a
// child process of its own: the larger of the coordinator's and the largest worker's.
long BatchPeakRssKb(std::int64_t episodes) {
  int fd[2];
  if (::pipe(fd) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fd[0]);
    BatchSeconds({"episode.duration=1", "episode.settle_time=0.5"}, episodes, 2);
    rusage self{};
    rusage children{};
    ::getrusage(RUSAGE_SELF, &self);
    ::getrusage(RUSAGE_CHILDREN, &children);
    const long peak = std::max(self.ru_maxrss, children.ru_maxrss);
    const ssize_t written = ::write(fd[1], &peak, sizeof peak);
    ::_exit(written == static_cast<ssize_t>(sizeof peak) ? 0 : 1);
  }
  ::close(fd[1]);
  long peak = -1;
  if (::read(fd[0], &peak, sizeof peak) != static_cast<ssize_t>(sizeof peak)) peak = -1;
  ::close(fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return peak;
}

// 4. 2 workers against 1 on the same 12 hover episodes of 10 s (rounds alternated, the
//    median of the per-round ratios; needs 2 free cores), and peak RSS of a 40- and a
//    400-episode batch of 1 s episodes (flat: the rows stream to disk).
void BM_BatchTargets(benchmark::State& state) {
  constexpr int kRounds = 3;
  const std::vector<std::string> sets = {"episode.duration=10"};
  for (auto _ : state) {
    std::vector<double> one, two, ratio;
    for (int r = 0; r < kRounds; ++r) {
      const double t1 = BatchSeconds(sets, 12, 1);
      const double t2 = BatchSeconds(sets, 12, 2);
      one.push_back(t1);
      two.push_back(t2);
      ratio.push_back(t1 / t2);
    }
    const long rss_small = BatchPeakRssKb(40);
    const long rss_large = BatchPeakRssKb(400);
    state.counters["4_workers_1_s"] = Median(one);
    state.counters["4_workers_2_s"] = Median(two);
    state.counters["4_workers_2_over_1"] = Median(ratio);
    state.counters["4_rss_40_kB"] = static_cast<double>(rss_small);
    state.counters["4_rss_400_kB"] = static_cast<double>(rss_large);
    std::printf(
        "batch targets (wall clock, medians of %d alternated rounds; %d cores here):\n"
        "  4 12 episodes of 10 s: 1 worker %.2f s, 2 workers %.2f s, speed-up %.2f "
        "(target >= 1.9)\n"
        "  4 peak RSS, 40 vs 400 episodes: %ld vs %ld kB (target: flat)\n",
        kRounds, AvailableCores(), Median(one), Median(two), Median(ratio), rss_small, rss_large);
  }
}
BENCHMARK(BM_BatchTargets)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace deltabench::bench
