#pragma once

// Helpers shared by the benchmarks of bench/perf.

#include <algorithm>
#include <ctime>
#include <vector>

namespace deltabench::bench::perf {

inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// CPU time of this thread [s]: on a shared machine it leaves out the time other processes
// hold the core (wall time would count it)
inline double ThreadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace deltabench::bench::perf
