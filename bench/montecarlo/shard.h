#pragma once

#include <cstdint>
#include <string>
#include <vector>

/// Scheduler array shards of a Monte Carlo batch.
///
/// `deltabench batch ... --shard K/N` runs only the episodes whose index satisfies
/// index % N == K - 1 (deterministic, independent of the machine and of the other shards)
/// and writes their rows to DIR_K/episodes.csv (sorted by index) and a manifest whose
/// batch.hash identifies the batch (config, randomisation, master seed, episode count,
/// columns) and whose batch.shard records K, N and the shard's episode count; no summary.
/// `deltabench merge DIR_1 ... DIR_N --out DIR` checks the shards and writes episodes.csv,
/// summary.json and summary.md byte-identical to those of a single run of the batch.
namespace deltabench::bench {

/// The identity of a shard's rows: "fnv1a64:" and the 64-bit FNV-1a hash (the hash of a
/// plug-in's contents, bench/io/atomic_file.h FileContentHash) of the bytes of its sorted
/// episodes.csv, header included. A completed shard's manifest records it as
/// batch.shard.rows; merge refuses a shard whose episodes.csv no longer has it (a metric,
/// a status or a row edited, added or dropped since). A check of integrity against edits
/// and damage, not a signature: whoever edits the rows can write the hash too.
std::string EpisodeRowsHash(const std::string& episodes_csv);

struct ShardSpec {
  std::int64_t index{0};  ///< 0-based (K - 1)
  std::int64_t count{0};  ///< N
};

/// Parses "K/N" (1 <= K <= N). Throws InputError naming --shard.
ShardSpec ParseShard(const std::string& text);

struct MergeReport {
  std::int64_t episodes{0};
  std::int64_t failed{0};
  std::int64_t telemetry_files{0};
};

/// Merges the shard directories `dirs` (any order) into `out_dir`: every shard of one
/// batch (same manifest hash and shard count), each complete, its episodes.csv the bytes its
/// manifest's batch.shard.rows names (EpisodeRowsHash), none missing or given twice, every
/// episode present exactly once. Writes DIR/episodes.csv, summary.json, summary.md,
/// manifest.json (a single run's manifest: that of shard 1 without batch.shard, with
/// batch.jobs the sum over the shards and batch.merged_from the shard directories) and
/// copies the shards' telemetry. Every check comes before anything is written: throws
/// InputError (missing shards named, a duplicated or foreign shard named with its
/// directory, an out_dir that already holds a batch).
MergeReport MergeShards(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace deltabench::bench
