#include "bench/montecarlo/batch.h"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "bench/episode/episode.h"
#include "bench/episode/plugin_controller.h"
#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/io/output_dir.h"
#include "bench/montecarlo/shard.h"
#include "bench/scenario/manifest.h"
#include "bench/scenario/params.h"
#include "bench/scenario/scenario.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kFormatVersion = 1;  // of episodes.csv; part of the batch hash

// ---------------------------------------------------------------- small helpers



std::string Hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// true when episode `index` belongs to this invocation (every episode unless sharded)
bool InShard(const BatchOptions& o, std::int64_t index) {
  return o.shard_count < 1 || index % o.shard_count == o.shard_index;
}

std::int64_t ShardEpisodes(const BatchOptions& o) {
  if (o.shard_count < 1) return o.episodes;
  return o.episodes / o.shard_count + (o.shard_index < o.episodes % o.shard_count ? 1 : 0);
}

std::string ShardText(const BatchOptions& o) {
  return o.shard_count < 1 ? std::string("none")
                           : std::to_string(o.shard_index + 1) + "/" + std::to_string(o.shard_count);
}


// ---------------------------------------------------------------- per-cell state

struct CellState {
  BatchCell* cell{nullptr};
  std::vector<std::string> header;
  std::string header_line;
  std::uint64_t hash{0};
  std::vector<bool> done;
  std::vector<std::string> kept_rows;  // valid rows found on resume (rewritten at start)
  std::unique_ptr<AppendFile> rows;    // episodes.csv while the batch runs
  std::shared_ptr<const OutputDirLock> lock;
  CellReport report;
  int index_width{1};
};

std::string EpisodeCsvPath(const CellState& s) { return s.cell->out_dir + "/episodes.csv"; }

// the seed of episode `index`: the design's, else EpisodeSeed of the master seed
std::uint64_t SeedOf(const BatchCell& cell, const BatchOptions& options, std::int64_t index) {
  return cell.design ? cell.design->seeds.at(static_cast<std::size_t>(index))
                     : EpisodeSeed(options.seed, static_cast<std::uint64_t>(index));
}

// the drawn columns: the design's keys, then the randomised ones
std::size_t DrawnCount(const BatchCell& cell) {
  return (cell.design ? cell.design->keys.size() : 0) + cell.scenario.randomizer.entries().size();
}

// sets episode `index`'s design values and draws into `config`, appending their text to
// `drawn` as it goes (so that a rejected draw leaves the values before it)
void ApplyDraws(const BatchCell& cell, std::int64_t index, std::uint64_t seed,
                ScenarioConfig* config, std::vector<std::string>* drawn) {
  if (cell.design) *drawn = cell.design->Apply(config, index);
  for (std::string& v : cell.scenario.randomizer.Apply(*config, seed)) drawn->push_back(std::move(v));
}

std::uint64_t BatchHash(const CellState& s, const BatchOptions& options) {
  std::string text = "format=" + std::to_string(kFormatVersion) + "\n";
  for (const auto& [key, value] : ParamTable::Scenario().Dump(s.cell->scenario.config)) {
    text += key + "=" + value + "\n";
  }
  for (const RandomizeEntry& e : s.cell->scenario.randomizer.entries()) {
    text += "randomize." + e.ref.key() + "=" + e.dist.Text() + "\n";
  }
  if (s.cell->design) text += "design=" + Hex64(s.cell->design->Hash()) + "\n";
  text += "master_seed=" + std::to_string(options.seed) + "\n";
  text += "episodes=" + std::to_string(options.episodes) + "\n";
  text += "header=" + s.header_line + "\n";
  // which telemetry it keeps (a resumed batch with another policy would mix the two)
  text += "telemetry=" + options.telemetry.Text() + "\n";
  // what the table keys do not hold: the plug-in's own bytes (a library replaced at the same
  // path is another controller), its [plugin] keys and the timed events
  const ScenarioConfig& c = s.cell->scenario.config;
  if (!c.controller_plugin.empty()) {
    text += "plugin.contents=" + FileContentHash(c.controller_plugin) + "\n";
  }
  for (const auto& [key, value] : c.plugin_config) text += "plugin." + key + "=" + value + "\n";
  for (const EventEntry& e : c.events) text += "events." + e.name + "=" + e.text + "\n";
  // a controller supplied by the embedding program is told apart by its name
  if (c.controller == "external" && c.external_controller) {
    text += "external_controller=" + c.external_controller->name() + "\n";
  }
  return Fnv1a64(text);
}

nlohmann::ordered_json CellManifest(const CellState& s, const BatchOptions& options,
                                    bool complete) {
  nlohmann::ordered_json j =
      Manifest(s.cell->scenario.config, s.cell->config_path, options.command_line, "batch");
  // the start of the cell's configuration (randomised keys at their configured values; an
  // episode whose draws change the mean wind or the vehicle starts at its own trim)
  j["start"] = StartJson(CheckEpisode(s.cell->scenario.config, false));
  nlohmann::ordered_json b;
  b["episodes"] = options.episodes;
  b["master_seed"] = options.seed;
  b["episode_seed"] = s.cell->design ? "the design's seed of row index"
                                      : "RandomStream(master_seed, index).NextU64()";
  b["parameter_draws"] =
      "RandomStream(episode_seed, streams::kParameters).Derive(fnv1a64(key)).Uniform()";
  nlohmann::ordered_json r = nlohmann::ordered_json::object();
  for (const RandomizeEntry& e : s.cell->scenario.randomizer.entries()) r[e.ref.key()] = e.dist.Text();
  b["randomize"] = r;
  nlohmann::ordered_json l = nlohmann::ordered_json::object();
  for (const auto& [k, v] : s.cell->labels) l[k] = v;
  b["cell"] = l;
  if (s.cell->design) {
    nlohmann::ordered_json d;
    d["kind"] = s.cell->design->kind;
    d["keys"] = s.cell->design->names();
    d["rows"] = s.cell->design->size();
    d["hash"] = Hex64(s.cell->design->Hash());
    b["design"] = d;
  }
  b["telemetry"] = options.telemetry.Text();
  b["columns"] = s.header;
  b["hash"] = Hex64(s.hash);
  b["complete"] = complete;
  if (options.shard_count >= 1) {
    nlohmann::ordered_json sh;
    sh["index"] = options.shard_index + 1;
    sh["count"] = options.shard_count;
    sh["episodes"] = ShardEpisodes(options);
    sh["assignment"] = "index % count == index_1based - 1";
    b["shard"] = sh;
  }
  j["batch"] = b;
  return j;
}

// A cell's state before its directory is read: the header of its episodes.csv, its hash,
// no episode done.
CellState NewCellState(BatchCell* cell, const BatchOptions& options) {
  CellState s;
  s.cell = cell;
  s.header = {"index", "seed"};
  if (cell->design) {
    cell->design->Validate();
    if (cell->design->size() != options.episodes) {
      throw std::logic_error("a batch cell with a design of " + std::to_string(cell->design->size()) +
                             " rows run with " + std::to_string(options.episodes) + " episodes");
    }
    for (const std::string& k : cell->design->names()) s.header.push_back(k);
  }
  for (const std::string& k : cell->scenario.randomizer.keys()) s.header.push_back(k);
  for (const std::string& m : MetricNames()) s.header.push_back(m);
  s.header.push_back("status");
  s.header.push_back("reason");
  for (std::size_t i = 0; i < s.header.size(); ++i) s.header_line += (i ? "," : "") + CsvQuote(s.header[i]);
  s.hash = BatchHash(s, options);
  s.done.assign(static_cast<std::size_t>(options.episodes), false);
  s.report.episodes = ShardEpisodes(options);
  s.index_width = static_cast<int>(std::to_string(std::max<std::int64_t>(options.episodes - 1, 0)).size());
  return s;
}

// Checks that the manifest in the cell's directory is of this very batch and shard.
void CheckStoredBatch(const CellState& s, const BatchOptions& options,
                      const std::string& manifest_path) {
  const std::string& dir = s.cell->out_dir;
  std::string stored;
  std::string stored_shard = "none";
  try {
    const nlohmann::json m = nlohmann::json::parse(ReadFileText(manifest_path));
    stored = m.at("batch").at("hash").get<std::string>();
    if (m.at("batch").contains("shard")) {
      const nlohmann::json& sh = m.at("batch").at("shard");
      stored_shard = std::to_string(sh.at("index").get<std::int64_t>()) + "/" +
                     std::to_string(sh.at("count").get<std::int64_t>());
    }
  } catch (const std::exception& e) {
    throw InputError(std::string(options.resume ? "--resume: " : "--out " + dir + ": ") +
                     manifest_path + " is not a batch manifest (" + e.what() + ")");
  }
  if (stored != Hex64(s.hash)) {
    throw InputError(std::string(options.resume ? "--resume: " : "--out ") + dir +
                     (options.resume ? " holds" : " already holds a batch:") +
                     " a different batch (config, plug-in, randomisation, seed, episode count "
                     "or --telemetry differ: manifest hash " +
                     stored + ", this batch " + Hex64(s.hash) + "); refusing to " +
                     (options.resume ? "resume" : "overwrite") +
                     " it; choose another output directory");
  }
  if (stored_shard != ShardText(options)) {
    throw InputError(std::string(options.resume ? "--resume: " : "--out ") + dir + " holds shard " +
                     stored_shard + " of the batch, not " + ShardText(options) + "; refusing to " +
                     (options.resume ? "resume" : "overwrite") + " it");
  }
}

// The rows of the cell's episodes.csv that are rows of this batch, the first copy of each
// episode, marked done in `s`.
std::vector<std::string> RecordedRows(CellState* s, const BatchOptions& options,
                                      const std::string& csv_path) {
  const std::vector<std::string> lines = CompleteLines(ReadFileText(csv_path));
  if (lines.empty() || lines[0] != s->header_line) {
    throw InputError(
        std::string(options.resume ? "--resume: " : "--out " + s->cell->out_dir + ": ") + csv_path +
        " does not start with the expected header");
  }
  std::vector<std::string> rows;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::vector<std::string> cells;
    try {
      cells = CsvSplit(lines[k]);
    } catch (const std::runtime_error&) {
      continue;
    }
    std::int64_t index = 0;
    std::uint64_t seed = 0;
    if (cells.size() != s->header.size() || !ParseInt64(cells[0], &index) || index < 0 ||
        index >= options.episodes || !ParseUint64(cells[1], &seed) ||
        seed != SeedOf(*s->cell, options, index) || !InShard(options, index)) {
      continue;  // not a row of this batch (e.g. cut short by a kill)
    }
    if (s->done[static_cast<std::size_t>(index)]) continue;  // keep the first copy
    s->done[static_cast<std::size_t>(index)] = true;
    rows.push_back(lines[k]);
  }
  return rows;
}

// --resume keeps the results; the bench's failures (and with --retry-failed every failed
// flight) run again.
void KeepResults(CellState* s, const std::vector<std::string>& rows, const BatchOptions& options) {
  std::fill(s->done.begin(), s->done.end(), false);
  for (const std::string& row : rows) {
    const std::vector<std::string> cells = CsvSplit(row);
    const std::string& status = cells[cells.size() - 2];
    if (IsBenchStatus(status) || (options.retry_failed && status != "ok")) continue;
    std::int64_t index = 0;
    (void)ParseInt64(cells[0], &index);
    s->done[static_cast<std::size_t>(index)] = true;
    s->kept_rows.push_back(row);
  }
}

// Builds the header, hash and (for resume) the rows already done. Writes nothing.
CellState PrepareCell(BatchCell* cell, const BatchOptions& options) {
  CellState s = NewCellState(cell, options);
  // an input error of the cell's configuration would fail every episode
  CheckEpisode(cell->scenario.config, options.telemetry.mode != TelemetryPolicy::Mode::kNone);
  const std::string dir = cell->out_dir;
  if (fs::exists(dir) && !fs::is_directory(dir)) {
    throw InputError("--out " + dir + ": exists and is not a directory");
  }
  const std::string manifest_path = dir + "/manifest.json";
  const std::string csv_path = dir + "/episodes.csv";
  const bool has_manifest = fs::exists(manifest_path);
  const bool has_csv = fs::exists(csv_path);
  if (!has_manifest && !has_csv) return s;
  if (!has_manifest) {
    // the manifest is written first: a batch of this version never leaves this state
    throw InputError("--out " + dir + ": " + csv_path +
                     " has no manifest.json beside it, so its rows cannot be checked against "
                     "this batch; remove it (or choose another output directory) and start again");
  }
  CheckStoredBatch(s, options, manifest_path);
  if (!has_csv) return s;  // killed right after the manifest: nothing recorded yet
  const std::vector<std::string> rows = RecordedRows(&s, options, csv_path);
  if (!options.resume) {
    if (!rows.empty()) {
      throw InputError("--out " + dir + " already holds a batch (" + std::to_string(rows.size()) +
                       " of " + std::to_string(ShardEpisodes(options)) +
                       " episodes recorded); pass --resume to continue it (--retry-failed to "
                       "also fly its failed episodes again), or choose another output directory");
    }
    // the start of this very batch, killed before any episode was recorded: start again
    s.done.assign(s.done.size(), false);
    return s;
  }
  KeepResults(&s, rows, options);
  return s;
}

void OpenCell(CellState* s, const BatchOptions& options) {
  if (options.telemetry.mode != TelemetryPolicy::Mode::kNone) {
    PrepareOutputDir(s->cell->out_dir + "/telemetry");
  }
  // the manifest first (a directory with episodes.csv always has one), marked incomplete,
  // and no summary of an earlier run while this one changes the table
  WriteFileAtomic(s->cell->out_dir + "/manifest.json",
                  CellManifest(*s, options, false).dump(2) + "\n");
  for (const char* name : {"/summary.json", "/summary.md"}) {
    std::error_code ec;
    fs::remove(s->cell->out_dir + name, ec);
  }
  // the table as it should be: the header and the rows kept (drops a cut-off line)
  std::string text = s->header_line + "\n";
  for (const std::string& row : s->kept_rows) text += row + "\n";
  s->kept_rows.clear();
  s->kept_rows.shrink_to_fit();
  WriteFileAtomic(EpisodeCsvPath(*s), text);
  s->rows = std::make_unique<AppendFile>(EpisodeCsvPath(*s));
}

// ---------------------------------------------------------------- one episode -> one row


std::string TelemetryPath(const CellState& s, std::int64_t index) {
  std::string name = std::to_string(index);
  if (static_cast<int>(name.size()) < std::max(6, s.index_width)) {
    name.insert(0, static_cast<std::size_t>(std::max(6, s.index_width)) - name.size(), '0');
  }
  return s.cell->out_dir + "/telemetry/" + name + ".csv";
}

std::string RunOneEpisode(const CellState& s, std::int64_t index, const BatchOptions& options) {
  const std::uint64_t seed = SeedOf(*s.cell, options, index);
  const std::size_t n_drawn = DrawnCount(*s.cell);
  ScenarioConfig config = s.cell->scenario.config;
  config.episode.seed = seed;
  std::vector<std::string> drawn;
  try {
    ApplyDraws(*s.cell, index, seed, &config, &drawn);
    ValidateScenario(config);
  } catch (const std::exception& e) {
    return FormatRow(index, seed, drawn, n_drawn, nullptr, kStatusError, e.what());
  }
  EpisodeOptions eo;
  if (options.telemetry.MayKeep(index)) {
    eo.telemetry_path = TelemetryPath(s, index);
    const TelemetryPolicy policy = options.telemetry;
    eo.keep_telemetry = [policy, index](EpisodeStatus status) {
      return policy.Keep(index, status == EpisodeStatus::kOk);
    };
  }
  EpisodeResult result;
  try {
    result = RunEpisode(config, eo);
  } catch (const OutputError& e) {
    // the machine, not the flight: the row is not a result and --resume runs it again
    return FormatRow(index, seed, drawn, n_drawn, nullptr, kStatusBenchError, e.what());
  } catch (const std::bad_alloc&) {
    return FormatRow(index, seed, drawn, n_drawn, nullptr, kStatusBenchError,
                     "out of memory while flying the episode");
  } catch (const std::exception& e) {
    return FormatRow(index, seed, drawn, n_drawn, nullptr, kStatusError, e.what());
  }
  std::vector<double> metrics;
  for (const auto& [name, value] : MetricList(result.metrics)) metrics.push_back(value);
  return FormatRow(index, seed, drawn, n_drawn, &metrics, StatusName(result.status), result.reason);
}

// the row of an episode whose worker died or was killed by the watchdog: its draws, no
// metrics, status "timeout", "killed" (from outside: the machine) or "crashed" (its code)
std::string EndedRow(const CellState& s, std::int64_t index, const BatchOptions& options,
                     const WorkerEnd& how) {
  const std::uint64_t seed = SeedOf(*s.cell, options, index);
  ScenarioConfig config = s.cell->scenario.config;
  std::vector<std::string> drawn;
  try {
    ApplyDraws(*s.cell, index, seed, &config, &drawn);
  } catch (const std::exception&) {
    drawn.clear();
  }
  const char* status = how.timed_out      ? kStatusTimeout
                       : how.from_outside ? kStatusKilled
                                          : kStatusCrashed;
  return FormatRow(index, seed, drawn, DrawnCount(*s.cell), nullptr, status, how.reason);
}

// the wall-clock limit of episode `index` of cell `s` [s]: the option, else the default of
// its (possibly drawn) duration
double EpisodeTimeLimit(const CellState& s, std::int64_t index, const BatchOptions& options) {
  if (options.episode_timeout_s > 0.0) return options.episode_timeout_s;
  double duration = s.cell->scenario.config.episode.duration;
  if (s.cell->scenario.randomizer.Has("episode.duration") || s.cell->design) {
    ScenarioConfig config = s.cell->scenario.config;
    try {
      std::vector<std::string> drawn;
      ApplyDraws(*s.cell, index, SeedOf(*s.cell, options, index), &config, &drawn);
      duration = config.episode.duration;
    } catch (const std::exception&) {
      // the episode fails at its draw; the limit of the base duration
    }
  }
  return DefaultEpisodeTimeout(duration);
}

// ---------------------------------------------------------------- final files

// telemetry of episodes cut short by a kill or the watchdog
void RemoveTelemetryTemporaries(const CellState& s) {
  RemoveTemporaries(s.cell->out_dir + "/telemetry");
}

void FinalizeCell(CellState* s, const BatchOptions& options) {
  if (s->rows) {
    s->rows->Close();
    s->rows.reset();
  }
  const std::vector<std::string> lines = CompleteLines(ReadFileText(EpisodeCsvPath(*s)));
  std::vector<std::pair<std::int64_t, std::size_t>> order;  // (index, line)
  std::vector<bool> seen(static_cast<std::size_t>(options.episodes), false);
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::int64_t index = 0;
    const auto comma = lines[k].find(',');
    if (!ParseInt64(lines[k].substr(0, comma), &index) || index < 0 || index >= options.episodes) {
      throw std::runtime_error(EpisodeCsvPath(*s) + ": unexpected row " + std::to_string(k));
    }
    if (seen[static_cast<std::size_t>(index)]) continue;
    seen[static_cast<std::size_t>(index)] = true;
    order.emplace_back(index, k);
  }
  if (static_cast<std::int64_t>(order.size()) != ShardEpisodes(options)) {
    throw std::runtime_error(EpisodeCsvPath(*s) + ": " + std::to_string(order.size()) + " of " +
                             std::to_string(ShardEpisodes(options)) + " episodes present");
  }
  std::sort(order.begin(), order.end());
  std::string text = lines[0] + "\n";
  std::map<std::string, std::int64_t> lost;
  for (const auto& [index, k] : order) {
    text += lines[k] + "\n";
    const std::vector<std::string> cells = CsvSplit(lines[k]);
    if (cells.size() >= 2 && IsBenchStatus(cells[cells.size() - 2])) {
      ++lost[cells[cells.size() - 2]];
      if (s->report.first_lost.empty()) {
        s->report.first_lost = "episode " + cells[0] + ": " + cells.back();
      }
    }
  }
  WriteFileAtomic(EpisodeCsvPath(*s), text);
  for (const auto& [status, n] : lost) {
    s->report.lost += n;
    s->report.lost_statuses +=
        (s->report.lost_statuses.empty() ? "" : ", ") + status + " " + std::to_string(n);
  }
  if (s->report.lost > 0) {
    // not every episode has a result: no summary, the manifest stays incomplete
    s->report.failed =
        static_cast<std::int64_t>(std::count_if(order.begin(), order.end(), [&](const auto& o) {
          const std::vector<std::string> cells = CsvSplit(lines[o.second]);
          return cells[cells.size() - 2] != "ok";
        }));
    RemoveTelemetryTemporaries(*s);
    return;
  }
  if (options.shard_count >= 1) {  // a shard: the summary is written by `deltabench merge`
    const EpisodeTable shard_table = ReadEpisodeTable(EpisodeCsvPath(*s));
    s->report.failed = shard_table.failures();
  } else {
    const EpisodeTable table = ReadEpisodeTable(EpisodeCsvPath(*s));
    const BatchSummary summary = SummarizeTable(table);
    s->report.failed = summary.failures;
    WriteBatchSummary(s->cell->out_dir, summary, options.seed, s->cell->scenario.config.episode.name,
                      ControllerDisplayName(s->cell->scenario.config), s->cell->labels);
  }
  nlohmann::ordered_json manifest = CellManifest(*s, options, true);
  // a shard's rows as they are now, for merge to check (bench/montecarlo/shard.h)
  if (options.shard_count >= 1) manifest["batch"]["shard"]["rows"] = EpisodeRowsHash(text);
  WriteFileAtomic(s->cell->out_dir + "/manifest.json", manifest.dump(2) + "\n");
  RemoveTelemetryTemporaries(*s);
}


}  // namespace





// ---------------------------------------------------------------- public

double DefaultEpisodeTimeout(double duration) { return std::max(60.0, 20.0 * duration); }

std::int64_t BatchReport::lost() const {
  std::int64_t n = 0;
  for (const CellReport& c : cells) n += c.lost;
  return n;
}

std::string LostEpisodesText(const std::vector<BatchCell>& cells, const BatchReport& report) {
  std::string text;
  for (std::size_t c = 0; c < cells.size() && c < report.cells.size(); ++c) {
    const CellReport& r = report.cells[c];
    if (r.lost == 0) continue;
    text += cells[c].out_dir + ": " + std::to_string(r.lost) + " of " + std::to_string(r.episodes) +
            " episodes were lost to the bench or the machine (" + r.lost_statuses + "; " +
            r.first_lost +
            "), so the batch has no summary yet: run the same command with --resume to fly "
            "them again\n";
  }
  return text;
}

bool TelemetryPolicy::MayKeep(std::int64_t index) const {
  switch (mode) {
    case Mode::kNone:
      return false;
    case Mode::kFailed:
    case Mode::kAll:
      return true;
    case Mode::kFirst:
      return index < first;
  }
  return false;
}

bool TelemetryPolicy::Keep(std::int64_t index, bool ok) const {
  return mode == Mode::kFailed ? !ok : MayKeep(index);
}

std::string TelemetryPolicy::Text() const {
  switch (mode) {
    case Mode::kNone:
      return "none";
    case Mode::kFailed:
      return "failed";
    case Mode::kAll:
      return "all";
    case Mode::kFirst:
      return "first:" + std::to_string(first);
  }
  return "none";
}

TelemetryPolicy ParseTelemetryPolicy(const std::string& text) {
  TelemetryPolicy p;
  if (text == "none") return p;
  if (text == "failed") {
    p.mode = TelemetryPolicy::Mode::kFailed;
    return p;
  }
  if (text == "all") {
    p.mode = TelemetryPolicy::Mode::kAll;
    return p;
  }
  std::int64_t k = 0;
  if (text.rfind("first:", 0) == 0 && ParseInt64(text.substr(6), &k) && k >= 1) {
    p.mode = TelemetryPolicy::Mode::kFirst;
    p.first = k;
    return p;
  }
  throw InputError("--telemetry '" + text + "': expected none, failed, all or first:K (K >= 1)");
}

std::string RunBatchTask(const std::vector<BatchCell>& cells, const BatchOptions& options,
                         const BatchTask& task) {
  CellState s;
  s.cell = const_cast<BatchCell*>(&cells.at(task.cell));
  s.index_width = static_cast<int>(std::to_string(std::max<std::int64_t>(options.episodes - 1, 0)).size());
  if (options.before_episode) options.before_episode(task.cell, task.index);
  try {
    return RunOneEpisode(s, task.index, options);
  } catch (const std::exception& e) {
    return FormatRow(task.index, SeedOf(*s.cell, options, task.index), {}, DrawnCount(*s.cell),
                     nullptr, kStatusError, e.what());
  }
}











namespace {

void CheckBatchOptions(std::size_t cells, const BatchOptions& options) {
  if (options.episodes < 1 || options.episodes > kMaxEpisodes) {
    throw InputError("--episodes " + std::to_string(options.episodes) +
                     ": expected an integer in [1, " + std::to_string(kMaxEpisodes) + "]");
  }
  if (options.jobs < 0 || options.jobs > 4096) {
    throw InputError("--jobs " + std::to_string(options.jobs) +
                     ": expected an integer in [1, 4096] (0 or none: every core)");
  }
  if (options.shard_count >= 1 &&
      (options.shard_index < 0 || options.shard_index >= options.shard_count)) {
    throw InputError("--shard " + ShardText(options) + ": expected K/N with 1 <= K <= N");
  }
  if (!(options.episode_timeout_s >= 0.0) || options.episode_timeout_s > 1e9) {
    throw InputError("--episode-timeout " + FormatShort(options.episode_timeout_s) +
                     ": expected seconds in (0, 1e9] (0 or none: the default)");
  }
  const double to_run = static_cast<double>(cells) * static_cast<double>(ShardEpisodes(options));
  if (to_run > static_cast<double>(kMaxTasks)) {
    throw InputError("--episodes " + std::to_string(options.episodes) + ": " + FormatShort(to_run) +
                     " episodes in one invocation, more than " + std::to_string(kMaxTasks) +
                     "; split the batch with --shard K/N");
  }
}

// Every cell locked and prepared before anything is written; a directory that exists is
// locked before it is read, so that no other command changes it meanwhile.
std::vector<CellState> PrepareCells(std::vector<BatchCell>& cells, const BatchOptions& options,
                                    std::vector<std::shared_ptr<const OutputDirLock>>* locks) {
  locks->assign(cells.size(), nullptr);
  std::vector<CellState> states;
  states.reserve(cells.size());
  const std::string command = options.command_line.size() > 1 ? options.command_line[1] : "batch";
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (fs::is_directory(cells[c].out_dir)) {
      (*locks)[c] = LockOutputDir(cells[c].out_dir, OutputKind::kBatch, command);
    }
    states.push_back(PrepareCell(&cells[c], options));
  }
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if ((*locks)[c]) continue;
    (*locks)[c] = LockOutputDir(cells[c].out_dir, OutputKind::kBatch, command);
    // another command may have started it meanwhile: read it again, now that it is ours
    if (fs::exists(cells[c].out_dir + "/manifest.json") ||
        fs::exists(cells[c].out_dir + "/episodes.csv")) {
      states[c] = PrepareCell(&cells[c], options);
    }
  }
  for (std::size_t c = 0; c < states.size(); ++c) states[c].lock = (*locks)[c];
  return states;
}

// The episodes still to fly, cell by cell.
std::vector<BatchTask> PendingTasks(const std::vector<CellState>& states,
                                    const BatchOptions& options) {
  std::vector<BatchTask> tasks;
  for (std::size_t c = 0; c < states.size(); ++c) {
    for (std::int64_t i = 0; i < options.episodes; ++i) {
      if (!states[c].done[static_cast<std::size_t>(i)] && InShard(options, i)) tasks.push_back({c, i});
    }
  }
  return tasks;
}

// The tasks on forked worker processes of this machine.
void RunOnPool(const std::vector<BatchTask>& tasks, const std::vector<CellState>& states,
               const BatchOptions& options, int jobs, const TaskRun& run,
               const TaskRecord& record) {
  WorkerPoolOptions pool;
  pool.jobs = jobs;
  pool.progress = options.progress;
  for (const CellState& s : states) {
    pool.parent_only_fds.push_back(s.rows->fd());
    pool.parent_only_fds.push_back(s.lock->fd());
  }
  pool.ended = [&](const BatchTask& t, const WorkerEnd& how) {
    return EndedRow(states[t.cell], t.index, options, how);
  };
  pool.fork_hooks = options.fork_hooks;
  pool.time_limit_s = [&](const BatchTask& t) {
    return EpisodeTimeLimit(states[t.cell], t.index, options);
  };
  pool.failed = [](const std::string& row) {
    const std::vector<std::string> cols = CsvSplit(row);
    return cols[cols.size() - 2] != "ok";
  };
  RunOnWorkers(tasks, pool, run, record);
}

}  // namespace

BatchReport RunBatches(std::vector<BatchCell>& cells, const BatchOptions& options) {
  CheckBatchOptions(cells.size(), options);
  const auto start = Clock::now();
  std::vector<std::shared_ptr<const OutputDirLock>> locks;
  std::vector<CellState> states = PrepareCells(cells, options, &locks);
  const std::vector<BatchTask> tasks = PendingTasks(states, options);
  const int jobs = std::max(1, std::min<int>(options.jobs > 0 ? options.jobs : AvailableCores(),
                                             static_cast<int>(std::min<std::size_t>(tasks.size(), 1u << 20))));
  if (options.before_writing) options.before_writing();
  for (CellState& s : states) OpenCell(&s, options);

  const TaskRun run = [&](const BatchTask& t) { return RunBatchTask(cells, options, t); };
  const TaskRecord record = [&](const BatchTask& t, const std::string& row) {
    CellState& s = states[t.cell];
    s.rows->Append(row + "\n");  // one write per row: a kill never leaves half a row mid-file
    s.done[static_cast<std::size_t>(t.index)] = true;
    ++s.report.ran;
  };
  BatchReport report;
  report.jobs = jobs;
  try {
    if (options.executor) {
      options.executor(tasks, run, record);
    } else {
      RunOnPool(tasks, states, options, jobs, run, record);  // its workers ended, whatever comes
    }
    for (CellState& s : states) {
      FinalizeCell(&s, options);
      report.cells.push_back(s.report);
    }
  } catch (...) {
    // the parent failed (a full disk under episodes.csv, the summary or the manifest): the
    // telemetry its workers had open goes too, as it does when the batch ends
    for (const CellState& s : states) RemoveTelemetryTemporaries(s);
    throw;
  }
  report.locks = locks;
  report.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace deltabench::bench
