#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bench/montecarlo/episode_table.h"
#include "bench/stats/stats.h"

/// The statistics of one batch (summary.json, summary.md), computed from its episode table.
namespace deltabench::bench {

/// Statistics of one batch (what summary.json holds).
struct BatchSummary {
  std::int64_t episodes{0};
  std::int64_t failures{0};
  Interval failure_ci;  ///< Wilson 95 %
  std::vector<std::pair<std::string, std::int64_t>> status_counts;  ///< sorted by status
  std::vector<std::pair<std::string, Summary>> metrics;  ///< over the ok episodes
  std::vector<std::pair<std::string, Summary>> drawn;    ///< numeric drawn keys, all episodes
};

BatchSummary SummarizeTable(const EpisodeTable& table);

/// summary.json / summary.md texts of a batch.
std::string SummaryJson(const BatchSummary& summary, std::uint64_t master_seed);
std::string SummaryMarkdown(const BatchSummary& summary, const std::string& title);
/// Writes DIR/summary.json and DIR/summary.md of a batch of scenario `name` flown by
/// `controller` (display name) in the sweep cell `labels` (empty for a plain batch): the
/// same bytes whether the batch ran whole or its shards were merged.
void WriteBatchSummary(const std::string& dir, const BatchSummary& summary,
                       std::uint64_t master_seed, const std::string& name,
                       const std::string& controller,
                       const std::vector<std::pair<std::string, std::string>>& labels);


}  // namespace deltabench::bench
