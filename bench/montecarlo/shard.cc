#include "bench/montecarlo/shard.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "bench/episode/metrics.h"
#include "bench/io/atomic_file.h"
#include "bench/io/csv.h"
#include "bench/io/errors.h"
#include "bench/io/output_dir.h"
#include "bench/montecarlo/batch.h"
#include "bench/montecarlo/episode_table.h"
#include "bench/montecarlo/randomize.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string Slurp(const std::string& path) {
  try {
    return ReadFileText(path);
  } catch (const std::runtime_error&) {
    throw InputError("merge: cannot read " + path);
  }
}

std::string ShardName(std::int64_t index, std::int64_t count) {
  return std::to_string(index + 1) + "/" + std::to_string(count);
}

struct Shard {
  std::string dir;
  Json manifest;
  std::string hash;
  std::int64_t index{0};
  std::int64_t count{0};
  std::int64_t episodes{0};
  std::uint64_t master_seed{0};
  bool design{false};  // the seeds are the design's rows' (the hash covers them)
  // what the summary names: the scenario, the controller, the sweep cell's labels
  std::string episode_name;
  std::string controller;
  std::vector<std::pair<std::string, std::string>> labels;
  std::vector<std::string> columns;  // batch.columns: what the header must be
  std::vector<std::string> lines;    // episodes.csv, header first
};

// the statuses a batch writes (episode_table.h): the flights' and the bench's
bool KnownStatus(const std::string& status) {
  for (const EpisodeStatus e :
       {EpisodeStatus::kOk, EpisodeStatus::kNonFinite, EpisodeStatus::kFlipped,
        EpisodeStatus::kGroundContact, EpisodeStatus::kPositionBound, EpisodeStatus::kSpeedBound,
        EpisodeStatus::kServoSingularity, EpisodeStatus::kControllerError}) {
    if (status == StatusName(e)) return true;
  }
  for (const char* other :
       {kStatusCrashed, kStatusTimeout, kStatusError, kStatusKilled, kStatusBenchError}) {
    if (status == other) return true;
  }
  return false;
}

Shard LoadShard(const std::string& dir) {
  Shard s;
  s.dir = dir;
  const std::string path = dir + "/manifest.json";
  if (!fs::exists(path)) throw InputError("merge: " + dir + " has no manifest.json (not a batch shard)");
  try {
    s.manifest = Json::parse(Slurp(path));
    const Json& b = s.manifest.at("batch");
    s.hash = b.at("hash").get<std::string>();
    s.episodes = b.at("episodes").get<std::int64_t>();
    s.master_seed = b.at("master_seed").get<std::uint64_t>();
    s.design = b.contains("design");
    // read here, with the other fields, so that a manifest without them is refused before
    // anything is written
    s.episode_name = s.manifest.at("config").at("episode.name").get<std::string>();
    s.controller = s.manifest.at("controller").get<std::string>();
    for (const auto& [k, v] : b.at("cell").items()) s.labels.emplace_back(k, v.get<std::string>());
    s.columns = b.at("columns").get<std::vector<std::string>>();
    if (!b.contains("shard")) {
      throw InputError("merge: " + dir + " holds a whole batch, not a shard (no batch.shard in its manifest)");
    }
    s.index = b.at("shard").at("index").get<std::int64_t>() - 1;
    s.count = b.at("shard").at("count").get<std::int64_t>();
    if (!b.at("complete").get<bool>()) {
      throw InputError("merge: " + dir + " is an incomplete shard " + ShardName(s.index, s.count) +
                       "; finish it with the same deltabench batch command and --resume");
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError("merge: " + path + " is not a batch manifest (" + e.what() + ")");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw InputError("merge: " + path + ": batch.shard " + ShardName(s.index, s.count) + " is not K/N with 1 <= K <= N");
  }
  // what a batch can have run
  if (s.episodes < 1 || s.episodes > kMaxEpisodes) {
    throw InputError("merge: " + path + ": batch.episodes " + std::to_string(s.episodes) +
                     " is not in [1, " + std::to_string(kMaxEpisodes) + "]");
  }
  const std::string csv = dir + "/episodes.csv";
  const std::string text = Slurp(csv);
  // the rows are the ones the shard wrote when it completed: no metric, status or row
  // changed, added or dropped since
  const Json& shard = s.manifest.at("batch").at("shard");
  if (!shard.contains("rows") || !shard.at("rows").is_string()) {
    throw InputError("merge: " + path +
                     " records no hash of its rows (batch.shard.rows: a shard "
                     "of an older deltabench); finish it again with the same deltabench batch "
                     "command and --resume");
  }
  const std::string recorded = shard.at("rows").get<std::string>();
  const std::string now = EpisodeRowsHash(text);
  if (now != recorded) {
    throw InputError("merge: " + csv + " is not the file shard " + ShardName(s.index, s.count) +
                     " wrote: its rows hash to " + now + ", " + path + " records " + recorded +
                     " (a metric, status or row was changed since the shard completed); fly "
                     "the shard again");
  }
  s.lines = CompleteLines(text);
  if (!text.empty() && text.back() != '\n') {
    throw InputError("merge: " + csv + ": the last line is cut short");
  }
  if (s.lines.empty()) throw InputError("merge: " + csv + ": empty");
  // the header is the batch's (its columns are in the manifest's hash): the summary names
  // its drawn columns
  try {
    if (CsvSplit(s.lines[0]) != s.columns) {
      throw InputError("merge: " + csv + ": the header is not the manifest's batch.columns");
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError("merge: " + csv + ": " + e.what());
  }
  try {
    (void)ReadEpisodeTable(csv);  // every cell parses
  } catch (const std::exception& e) {
    throw InputError(std::string("merge: ") + e.what());
  }
  return s;
}

void CopyTelemetry(const Shard& s, const std::string& out_dir, MergeReport* report) {
  const fs::path from = fs::path(s.dir) / "telemetry";
  std::error_code ec;
  if (!fs::is_directory(from, ec)) return;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(from)) {
    if (entry.is_regular_file() && entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) return;
  PrepareOutputDir(out_dir + "/telemetry");
  for (const fs::path& f : files) {
    CopyFileDurably(f.string(), (fs::path(out_dir) / "telemetry" / f.filename()).string());
    ++report->telemetry_files;
  }
}

using ShardIndex = std::map<std::int64_t, std::size_t>;  // shard index -> position in shards

// Checks that the shards are of one batch, each once, none missing; returns them by index.
ShardIndex IndexShards(const std::vector<Shard>& shards) {
  const Shard& first = shards.front();
  ShardIndex by_index;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    const Shard& s = shards[k];
    if (s.hash != first.hash) {
      throw InputError("merge: " + s.dir + " is a shard of another batch than " + first.dir +
                       " (manifest hash " + s.hash + " vs " + first.hash +
                       ": config, randomisation, seed or episode count differ)");
    }
    if (s.count != first.count) {
      throw InputError("merge: " + s.dir + " is shard " + ShardName(s.index, s.count) + " but " +
                       first.dir + " is shard " + ShardName(first.index, first.count) +
                       " (different shard counts)");
    }
    const auto [it, inserted] = by_index.emplace(s.index, k);
    if (!inserted) {
      throw InputError("merge: shard " + ShardName(s.index, s.count) + " is given twice: " +
                       shards[it->second].dir + " and " + s.dir);
    }
    if (s.lines[0] != first.lines[0]) {
      throw InputError("merge: " + s.dir + "/episodes.csv has other columns than " + first.dir + "/episodes.csv");
    }
  }
  std::vector<std::string> missing;
  for (std::int64_t i = 0; i < first.count; ++i) {
    if (by_index.count(i) == 0) missing.push_back(ShardName(i, first.count));
  }
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw InputError("merge: missing shard" + std::string(missing.size() > 1 ? "s " : " ") + list + " of " +
                     std::to_string(first.count) + " (batch " + first.hash + ")");
  }
  return by_index;
}

// Places line `l` of a shard's episodes.csv at its episode in `rows`, once it is checked:
// its index in range and in the shard, its seed the episode's, the episode not yet placed.
void PlaceRow(const Shard& s, std::size_t l, std::vector<const std::string*>& rows) {
  const std::vector<std::string> cells = CsvSplit(s.lines[l]);
  std::int64_t e = 0;
  const std::string where = s.dir + "/episodes.csv:" + std::to_string(l + 1);
  if (!ParseInt64(cells[0], &e) || e < 0 || e >= s.episodes) {
    throw InputError("merge: " + where + ": index '" + cells[0] + "' is not in [0, " +
                     std::to_string(s.episodes) + ")");
  }
  if (e % s.count != s.index) {
    throw InputError("merge: " + where + ": episode " + cells[0] + " does not belong to shard " +
                     ShardName(s.index, s.count));
  }
  // the summary counts the statuses by name
  if (!KnownStatus(cells[cells.size() - 2])) {
    throw InputError("merge: " + where + ": episode " + cells[0] + " has no batch's status ('" +
                     cells[cells.size() - 2] + "')");
  }
  if (!s.design &&
      cells[1] != std::to_string(EpisodeSeed(s.master_seed, static_cast<std::uint64_t>(e)))) {
    throw InputError("merge: " + where + ": seed " + cells[1] + " is not episode " + cells[0] +
                     "'s seed for master seed " + std::to_string(s.master_seed));
  }
  if (rows[static_cast<std::size_t>(e)] != nullptr) {
    throw InputError("merge: " + where + ": episode " + cells[0] + " appears twice");
  }
  rows[static_cast<std::size_t>(e)] = &s.lines[l];
}

// The rows by episode: each episode once, in its shard, with its seed.
std::vector<const std::string*> CollectRows(const std::vector<Shard>& shards,
                                            const ShardIndex& by_index) {
  // fewer rows than episodes: some are missing (counted before a table of that size is made)
  std::size_t given = 0;
  for (const Shard& s : shards) given += s.lines.size() - 1;
  const auto episodes = static_cast<std::size_t>(shards.front().episodes);
  if (given < episodes) {
    throw InputError("merge: " + std::to_string(episodes - given) +
                     " episode(s) missing from the shards (" + std::to_string(given) +
                     " rows for " + std::to_string(episodes) + " episodes)");
  }
  std::vector<const std::string*> rows(episodes, nullptr);
  for (const auto& [index, k] : by_index) {
    for (std::size_t l = 1; l < shards[k].lines.size(); ++l) PlaceRow(shards[k], l, rows);
  }
  std::vector<std::int64_t> absent;
  for (std::size_t e = 0; e < rows.size(); ++e) {
    if (rows[e] == nullptr) absent.push_back(static_cast<std::int64_t>(e));
  }
  if (!absent.empty()) {
    std::string list;
    for (std::size_t k = 0; k < absent.size() && k < 10; ++k) list += (k ? ", " : "") + std::to_string(absent[k]);
    if (absent.size() > 10) list += ", ...";
    throw InputError("merge: " + std::to_string(absent.size()) + " episode(s) missing from the shards: " + list);
  }
  return rows;
}

void CheckNoBatchIn(const std::string& out_dir) {
  if (fs::exists(out_dir + "/manifest.json")) {
    throw InputError("merge: --out " + out_dir +
                     " already holds a batch; choose another directory");
  }
}

// The locks a merge holds: the shards stay as they are while they are read (no batch
// --resume on one meanwhile), and the output directory is the merge's.
struct MergeLocks {
  std::vector<std::shared_ptr<const OutputDirLock>> shards;
  std::shared_ptr<const OutputDirLock> out;
};

MergeLocks LockMerge(const std::vector<Shard>& shards, const std::string& out_dir) {
  if (fs::exists(out_dir) && !fs::is_directory(out_dir)) {
    throw InputError("merge: --out " + out_dir + ": exists and is not a directory");
  }
  CheckNoBatchIn(out_dir);
  MergeLocks locks;
  for (const Shard& s : shards) {
    locks.shards.push_back(LockOutputDir(s.dir, OutputKind::kBatch, "merge"));
  }
  locks.out = LockOutputDir(out_dir, OutputKind::kBatch, "merge");
  // the manifest is written last: without one, what is there is an interrupted merge
  CheckNoBatchIn(out_dir);
  return locks;
}

// The manifest of the first shard as a whole batch's: no shard, the shards it was merged
// from.
void WriteMergedManifest(const Json& m, const std::vector<Shard>& shards,
                         const ShardIndex& by_index, const std::string& out_dir) {
  Json manifest = m;
  Json& b = manifest["batch"];
  b.erase("shard");
  Json from = Json::array();
  for (const auto& [index, k] : by_index) from.push_back(shards[k].dir);
  b["complete"] = true;
  b["merged_from"] = from;
  WriteFileAtomic(out_dir + "/manifest.json", manifest.dump(2) + "\n");
}

}  // namespace

std::string EpisodeRowsHash(const std::string& episodes_csv) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx",
                static_cast<unsigned long long>(Fnv1a64(episodes_csv)));
  return buf;
}

ShardSpec ParseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  std::int64_t k = 0;
  std::int64_t n = 0;
  if (slash == std::string::npos || !ParseInt64(text.substr(0, slash), &k) ||
      !ParseInt64(text.substr(slash + 1), &n) || n < 1 || k < 1 || k > n || n > (1LL << 40)) {
    throw InputError("--shard '" + text + "': expected K/N with integers 1 <= K <= N (e.g. 2/8)");
  }
  return {k - 1, n};
}

MergeReport MergeShards(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("merge: no shard directories given");
  if (out_dir.empty()) throw InputError("merge: missing --out DIR");
  // ------------------------------------------------ every check first
  std::vector<Shard> shards;
  for (const std::string& d : dirs) shards.push_back(LoadShard(d));
  const Shard& first = shards.front();
  const ShardIndex by_index = IndexShards(shards);
  const std::vector<const std::string*> rows = CollectRows(shards, by_index);
  const MergeLocks locks = LockMerge(shards, out_dir);

  // ------------------------------------------------ the files of a single run
  MergeReport report;
  std::string text = first.lines[0] + "\n";
  for (const std::string* row : rows) text += *row + "\n";
  const std::string csv = out_dir + "/episodes.csv";
  WriteFileAtomic(csv, text);
  const EpisodeTable table = ReadEpisodeTable(csv);
  const BatchSummary summary = SummarizeTable(table);
  report.episodes = summary.episodes;
  report.failed = summary.failures;
  const Shard& one = shards[by_index.at(0)];
  WriteBatchSummary(out_dir, summary, first.master_seed, one.episode_name, one.controller,
                    one.labels);
  const Json& m = one.manifest;
  for (const auto& [index, k] : by_index) CopyTelemetry(shards[k], out_dir, &report);
  WriteMergedManifest(m, shards, by_index, out_dir);
  return report;
}

}  // namespace deltabench::bench
