#pragma once

#include <cstdint>
#include <string>
#include <vector>

/// The per-episode table of a batch (episodes.csv): one row per episode with its index,
/// seed, drawn parameters, metrics, status and reason.
namespace deltabench::bench {

/// The statuses an episode row can carry. Outcomes of the flight (results: `--resume`
/// keeps them, `--retry-failed` runs the failed ones again): StatusName() of each
/// EpisodeStatus ("ok", "non_finite", "flipped", "ground_contact", "position_bound",
/// "speed_bound", "servo_singularity", "controller_error") and
inline constexpr const char* kStatusCrashed = "crashed";  ///< the episode's code ended its
                                                          ///< worker (a fault signal, exit())
inline constexpr const char* kStatusTimeout = "timeout";  ///< past --episode-timeout
inline constexpr const char* kStatusError = "error";      ///< its drawn config cannot be flown
/// Failures of the bench or the machine (not results: the batch is not complete while a
/// row has one, and `--resume` runs the episode again):
inline constexpr const char* kStatusKilled = "killed";           ///< its worker was killed from
                                                                 ///< outside (SIGKILL: OOM killer)
inline constexpr const char* kStatusBenchError = "bench_error";  ///< an output could not be
                                                                 ///< written, memory ran out

/// True for the statuses that are failures of the bench or the machine, not of the flight
/// ("killed", "bench_error").
bool IsBenchStatus(const std::string& status);

/// The metric names of MetricList, in order (the metric columns of episodes.csv).
std::vector<std::string> MetricNames();

/// One row of episodes.csv: index, seed, the `drawn_count` drawn values (`drawn`, quoted;
/// missing ones empty), the metrics (empty cells when `metrics` is null), status and reason
/// (on one line).
std::string FormatRow(std::int64_t index, std::uint64_t seed, const std::vector<std::string>& drawn,
                      std::size_t drawn_count, const std::vector<double>* metrics,
                      const std::string& status, const std::string& reason);

/// The per-episode table of a finished batch, read back from its episodes.csv.
struct EpisodeTable {
  std::vector<std::string> drawn_keys;
  std::vector<std::string> metric_names;
  std::vector<std::int64_t> index;
  std::vector<std::uint64_t> seed;
  std::vector<std::string> status;
  std::vector<std::string> reason;
  std::vector<std::vector<std::string>> drawn;  ///< [key][row], text as drawn
  std::vector<std::vector<double>> metrics;     ///< [metric][row], NaN where empty
  /// Values of `metric` for the ok episodes, NaN for the others (row order): what
  /// summaries and paired comparisons use (a failed flight is in the failure rate).
  [[nodiscard]] std::vector<double> OkValues(const std::string& metric) const;
  [[nodiscard]] std::int64_t failures() const;
};

/// Reads an episodes.csv. Throws std::runtime_error for a missing or malformed file.
EpisodeTable ReadEpisodeTable(const std::string& path);

}  // namespace deltabench::bench
