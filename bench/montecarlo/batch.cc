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
#include "bench/io/errors.h"
#include "bench/io/atomic_file.h"
#include "bench/scenario/manifest.h"
#include "bench/scenario/params.h"
#include "bench/episode/plugin_controller.h"
#include "bench/scenario/scenario.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kFormatVersion = 1;  // of episodes.csv; part of the batch hash

// ---------------------------------------------------------------- small helpers

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

void WriteAll(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("write: ") + std::strerror(errno));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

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

std::vector<std::string> MetricNames() {
  std::vector<std::string> names;
  for (const auto& [name, value] : MetricList(EpisodeMetrics{})) names.push_back(name);
  return names;
}

// ---------------------------------------------------------------- per-cell state

struct CellState {
  BatchCell* cell{nullptr};
  std::vector<std::string> header;
  std::string header_line;
  std::uint64_t hash{0};
  std::vector<bool> done;
  std::vector<std::string> kept_rows;  // valid rows found on resume (rewritten at start)
  int fd{-1};                          // episodes.csv, O_APPEND
  CellReport report;
  int index_width{1};
};

std::string EpisodeCsvPath(const CellState& s) { return s.cell->out_dir + "/episodes.csv"; }

std::uint64_t BatchHash(const CellState& s, const BatchOptions& options) {
  std::string text = "format=" + std::to_string(kFormatVersion) + "\n";
  for (const auto& [key, value] : ParamTable::Scenario().Dump(s.cell->scenario.config)) {
    text += key + "=" + value + "\n";
  }
  for (const RandomizeEntry& e : s.cell->scenario.randomizer.entries()) {
    text += "randomize." + e.ref.key() + "=" + e.dist.Text() + "\n";
  }
  text += "master_seed=" + std::to_string(options.seed) + "\n";
  text += "episodes=" + std::to_string(options.episodes) + "\n";
  text += "header=" + s.header_line + "\n";
  return Fnv1a64(text);
}

nlohmann::ordered_json CellManifest(const CellState& s, const BatchOptions& options, int jobs,
                                    bool complete) {
  nlohmann::ordered_json j =
      Manifest(s.cell->scenario.config, s.cell->config_path, options.command_line);
  nlohmann::ordered_json b;
  b["episodes"] = options.episodes;
  b["master_seed"] = options.seed;
  b["episode_seed"] = "RandomStream(master_seed, index).NextU64()";
  b["parameter_draws"] =
      "RandomStream(episode_seed, streams::kParameters).Derive(fnv1a64(key)).Uniform()";
  nlohmann::ordered_json r = nlohmann::ordered_json::object();
  for (const RandomizeEntry& e : s.cell->scenario.randomizer.entries()) r[e.ref.key()] = e.dist.Text();
  b["randomize"] = r;
  nlohmann::ordered_json l = nlohmann::ordered_json::object();
  for (const auto& [k, v] : s.cell->labels) l[k] = v;
  b["cell"] = l;
  b["columns"] = s.header;
  b["hash"] = Hex64(s.hash);
  b["jobs"] = jobs;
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

// Builds the header, hash and (for resume) the rows already done. Writes nothing.
CellState PrepareCell(BatchCell* cell, const BatchOptions& options) {
  CellState s;
  s.cell = cell;
  s.header = {"index", "seed"};
  for (const std::string& k : cell->scenario.randomizer.keys()) s.header.push_back(k);
  for (const std::string& m : MetricNames()) s.header.push_back(m);
  s.header.push_back("status");
  s.header.push_back("reason");
  for (std::size_t i = 0; i < s.header.size(); ++i) s.header_line += (i ? "," : "") + CsvQuote(s.header[i]);
  s.hash = BatchHash(s, options);
  s.done.assign(static_cast<std::size_t>(options.episodes), false);
  s.report.episodes = ShardEpisodes(options);
  s.index_width = static_cast<int>(std::to_string(std::max<std::int64_t>(options.episodes - 1, 0)).size());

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
  if (!options.resume) {
    throw InputError("--out " + dir +
                     ": already holds a batch; pass --resume to continue it, or choose another "
                     "output directory");
  }
  if (!has_manifest) {
    throw InputError("--resume: " + csv_path + " has no manifest.json beside it; refusing to resume");
  }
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
    throw InputError("--resume: " + manifest_path + " is not a batch manifest (" + e.what() + ")");
  }
  if (stored != Hex64(s.hash)) {
    throw InputError("--resume: " + dir +
                     " holds a different batch (config, randomisation, seed or episode count "
                     "differ: manifest hash " + stored + ", this batch " + Hex64(s.hash) +
                     "); refusing to resume it");
  }
  if (stored_shard != ShardText(options)) {
    throw InputError("--resume: " + dir + " holds shard " + stored_shard + " of the batch, not " +
                     ShardText(options) + "; refusing to resume it");
  }
  if (!has_csv) return s;
  const std::vector<std::string> lines = CompleteLines(ReadFileText(csv_path));
  if (lines.empty() || lines[0] != s.header_line) {
    throw InputError("--resume: " + csv_path + " does not start with the expected header");
  }
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::vector<std::string> cells;
    try {
      cells = CsvSplit(lines[k]);
    } catch (const std::runtime_error&) {
      continue;
    }
    std::int64_t index = 0;
    std::uint64_t seed = 0;
    if (cells.size() != s.header.size() || !ParseInt64(cells[0], &index) || index < 0 ||
        index >= options.episodes || !ParseUint64(cells[1], &seed) ||
        seed != EpisodeSeed(options.seed, static_cast<std::uint64_t>(index)) ||
        !InShard(options, index)) {
      continue;  // not a row of this batch (e.g. cut short by a kill)
    }
    if (s.done[static_cast<std::size_t>(index)]) continue;  // keep the first copy
    s.done[static_cast<std::size_t>(index)] = true;
    s.kept_rows.push_back(lines[k]);
  }
  return s;
}

void OpenCell(CellState* s, const BatchOptions& options, int jobs) {
  PrepareOutputDir(s->cell->out_dir);
  if (options.telemetry.mode != TelemetryPolicy::Mode::kNone) {
    PrepareOutputDir(s->cell->out_dir + "/telemetry");
  }
  // the file as it should be: header and the valid rows found (drops a cut-off line)
  std::string text = s->header_line + "\n";
  for (const std::string& row : s->kept_rows) text += row + "\n";
  s->kept_rows.clear();
  s->kept_rows.shrink_to_fit();
  WriteFileAtomic(EpisodeCsvPath(*s), text);
  WriteFileAtomic(s->cell->out_dir + "/manifest.json",
                  CellManifest(*s, options, jobs, false).dump(2) + "\n");
  s->fd = ::open(EpisodeCsvPath(*s).c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (s->fd < 0) throw std::runtime_error("cannot open '" + EpisodeCsvPath(*s) + "' for appending");
}

// ---------------------------------------------------------------- one episode -> one row

std::string FormatRow(std::int64_t index, std::uint64_t seed, const std::vector<std::string>& drawn,
                      std::size_t drawn_count, const std::vector<double>* metrics,
                      const std::string& status, const std::string& reason) {
  std::string row = std::to_string(index) + "," + std::to_string(seed);
  for (std::size_t k = 0; k < drawn_count; ++k) {
    row += "," + (k < drawn.size() ? CsvQuote(drawn[k]) : std::string());
  }
  const std::size_t n_metrics = MetricNames().size();
  for (std::size_t k = 0; k < n_metrics; ++k) {
    row += ",";
    if (metrics != nullptr) row += FormatDouble((*metrics)[k]);
  }
  row += "," + CsvQuote(status) + "," + CsvQuote(OneLine(reason));
  return row;
}

std::string TelemetryPath(const CellState& s, std::int64_t index) {
  std::string name = std::to_string(index);
  if (static_cast<int>(name.size()) < std::max(6, s.index_width)) {
    name.insert(0, static_cast<std::size_t>(std::max(6, s.index_width)) - name.size(), '0');
  }
  return s.cell->out_dir + "/telemetry/" + name + ".csv";
}

std::string RunOneEpisode(const CellState& s, std::int64_t index, const BatchOptions& options) {
  const std::uint64_t seed = EpisodeSeed(options.seed, static_cast<std::uint64_t>(index));
  const Randomizer& randomizer = s.cell->scenario.randomizer;
  const std::size_t n_drawn = randomizer.entries().size();
  ScenarioConfig config = s.cell->scenario.config;
  config.episode.seed = seed;
  std::vector<std::string> drawn;
  try {
    drawn = randomizer.Apply(config, seed);
    ValidateScenario(config);
  } catch (const std::exception& e) {
    return FormatRow(index, seed, drawn, n_drawn, nullptr, kStatusError, e.what());
  }
  EpisodeOptions eo;
  const std::string telemetry = TelemetryPath(s, index);
  if (options.telemetry.MayKeep(index)) eo.telemetry_path = telemetry + ".partial";
  EpisodeResult result;
  try {
    result = RunEpisode(config, eo);
  } catch (const std::exception& e) {
    if (!eo.telemetry_path.empty()) std::remove(eo.telemetry_path.c_str());
    return FormatRow(index, seed, drawn, n_drawn, nullptr, kStatusError, e.what());
  }
  const bool ok = result.status == EpisodeStatus::kOk;
  if (!eo.telemetry_path.empty()) {
    if (options.telemetry.Keep(index, ok)) {
      std::rename(eo.telemetry_path.c_str(), telemetry.c_str());
    } else {
      std::remove(eo.telemetry_path.c_str());
    }
  }
  std::vector<double> metrics;
  for (const auto& [name, value] : MetricList(result.metrics)) metrics.push_back(value);
  return FormatRow(index, seed, drawn, n_drawn, &metrics, StatusName(result.status), result.reason);
}

// ---------------------------------------------------------------- worker processes

struct Task {
  std::size_t cell;
  std::int64_t index;
};

struct Worker {
  pid_t pid{-1};
  int task_fd{-1};    // parent writes task lines
  int result_fd{-1};  // parent reads row lines
  std::string buffer;
  std::optional<Task> in_flight;
};

[[noreturn]] void WorkerMain(int task_fd, int result_fd, pid_t parent,
                             const std::vector<CellState>& cells, const BatchOptions& options) {
  // die with the parent (a killed batch leaves no orphan workers behind)
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);
  std::signal(SIGPIPE, SIG_DFL);
  std::string buffer;
  char chunk[256];
  while (true) {
    const std::size_t nl = buffer.find('\n');
    if (nl == std::string::npos) {
      const ssize_t n = ::read(task_fd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(0);  // no more tasks
      buffer.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    const std::string line = buffer.substr(0, nl);
    buffer.erase(0, nl + 1);
    std::size_t cell = 0;
    long long index = 0;
    if (std::sscanf(line.c_str(), "%zu %lld", &cell, &index) != 2 || cell >= cells.size()) {
      ::_exit(3);
    }
    if (options.before_episode) options.before_episode(cell, index);
    std::string row;
    try {
      row = RunOneEpisode(cells[cell], index, options);
    } catch (const std::exception& e) {
      row = FormatRow(index, EpisodeSeed(options.seed, static_cast<std::uint64_t>(index)), {},
                      cells[cell].cell->scenario.randomizer.entries().size(), nullptr,
                      kStatusError, e.what());
    }
    try {
      WriteAll(result_fd, std::to_string(cell) + "\t" + row + "\n");
    } catch (const std::exception&) {
      ::_exit(4);
    }
  }
}

std::string DescribeExit(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::strsignal(sig);
    return "worker process killed by signal " + std::to_string(sig) + " (" +
           (name ? name : "unknown") + ") during the episode";
  }
  if (WIFEXITED(status)) {
    return "worker process exited with status " + std::to_string(WEXITSTATUS(status)) +
           " during the episode";
  }
  return "worker process ended during the episode";
}

class Pool {
 public:
  Pool(std::vector<CellState>& cells, const BatchOptions& options, std::deque<Task> tasks, int jobs)
      : cells_(cells), options_(options), pending_(std::move(tasks)), jobs_(jobs) {}

  void Run() {
    total_ = static_cast<std::int64_t>(pending_.size());
    start_ = Clock::now();
    for (int w = 0; w < jobs_ && !pending_.empty(); ++w) Spawn();
    while (Alive() > 0) {
      std::vector<pollfd> fds;
      std::vector<std::size_t> who;
      for (std::size_t w = 0; w < workers_.size(); ++w) {
        if (workers_[w].result_fd >= 0) {
          fds.push_back({workers_[w].result_fd, POLLIN, 0});
          who.push_back(w);
        }
      }
      const int ready = ::poll(fds.data(), fds.size(), 250);
      if (ready < 0 && errno != EINTR) throw std::runtime_error("poll failed");
      for (std::size_t k = 0; ready > 0 && k < fds.size(); ++k) {
        if (fds[k].revents != 0) Service(who[k]);
      }
      Progress(false);
    }
    Progress(true);
  }

 private:
  std::size_t Alive() const {
    return static_cast<std::size_t>(std::count_if(workers_.begin(), workers_.end(),
                                                  [](const Worker& w) { return w.result_fd >= 0; }));
  }

  void Spawn() {
    int task_pipe[2];
    int result_pipe[2];
    if (::pipe(task_pipe) != 0) throw std::runtime_error("pipe failed");
    if (::pipe(result_pipe) != 0) {
      ::close(task_pipe[0]);
      ::close(task_pipe[1]);
      throw std::runtime_error("pipe failed");
    }
    std::fflush(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
      for (int fd : {task_pipe[0], task_pipe[1], result_pipe[0], result_pipe[1]}) ::close(fd);
      throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(errno));
    }
    if (pid == 0) {
      // the child keeps only its own two pipe ends
      for (const Worker& w : workers_) {
        if (w.task_fd >= 0) ::close(w.task_fd);
        if (w.result_fd >= 0) ::close(w.result_fd);
      }
      for (const CellState& c : cells_) {
        if (c.fd >= 0) ::close(c.fd);
      }
      ::close(task_pipe[1]);
      ::close(result_pipe[0]);
      WorkerMain(task_pipe[0], result_pipe[1], parent, cells_, options_);
    }
    ::close(task_pipe[0]);
    ::close(result_pipe[1]);
    ::fcntl(task_pipe[1], F_SETFD, FD_CLOEXEC);
    ::fcntl(result_pipe[0], F_SETFD, FD_CLOEXEC);
    Worker w;
    w.pid = pid;
    w.task_fd = task_pipe[1];
    w.result_fd = result_pipe[0];
    workers_.push_back(std::move(w));
    Feed(workers_.size() - 1);
  }

  // gives worker w its next task, or closes its task pipe when there is none
  void Feed(std::size_t w) {
    Worker& worker = workers_[w];
    if (worker.task_fd < 0) return;
    if (pending_.empty()) {
      ::close(worker.task_fd);
      worker.task_fd = -1;
      return;
    }
    const Task t = pending_.front();
    try {
      WriteAll(worker.task_fd, std::to_string(t.cell) + " " + std::to_string(t.index) + "\n");
    } catch (const std::exception&) {
      // the worker is gone; the task stays pending and its EOF is handled in Service
      ::close(worker.task_fd);
      worker.task_fd = -1;
      return;
    }
    pending_.pop_front();
    worker.in_flight = t;
  }

  void Service(std::size_t w) {
    char chunk[65536];
    const ssize_t n = ::read(workers_[w].result_fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) return;
    if (n > 0) {
      workers_[w].buffer.append(chunk, static_cast<std::size_t>(n));
      std::size_t nl;
      while ((nl = workers_[w].buffer.find('\n')) != std::string::npos) {
        const std::string line = workers_[w].buffer.substr(0, nl);
        workers_[w].buffer.erase(0, nl + 1);
        const auto tab = line.find('\t');
        const std::size_t cell = std::stoul(line.substr(0, tab));
        Record(cell, line.substr(tab + 1));
        workers_[w].in_flight.reset();
        Feed(w);
      }
      return;
    }
    // end of file: the worker has exited
    Worker& worker = workers_[w];
    ::close(worker.result_fd);
    worker.result_fd = -1;
    if (worker.task_fd >= 0) {
      ::close(worker.task_fd);
      worker.task_fd = -1;
    }
    int status = 0;
    while (::waitpid(worker.pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (worker.in_flight) {
      const Task t = *worker.in_flight;
      worker.in_flight.reset();
      Record(t.cell, CrashedRow(t, DescribeExit(status)));
    }
    if (!pending_.empty()) Spawn();
  }

  std::string CrashedRow(const Task& t, const std::string& reason) const {
    const CellState& s = cells_[t.cell];
    const std::uint64_t seed = EpisodeSeed(options_.seed, static_cast<std::uint64_t>(t.index));
    ScenarioConfig config = s.cell->scenario.config;
    std::vector<std::string> drawn;
    try {
      drawn = s.cell->scenario.randomizer.Apply(config, seed);
    } catch (const std::exception&) {
      drawn.clear();
    }
    return FormatRow(t.index, seed, drawn, s.cell->scenario.randomizer.entries().size(), nullptr,
                     kStatusCrashed, reason);
  }

  void Record(std::size_t cell, const std::string& row) {
    CellState& s = cells_[cell];
    WriteAll(s.fd, row + "\n");  // one write per row: a kill never leaves half a row mid-file
    const std::vector<std::string> cells = CsvSplit(row);
    std::int64_t index = 0;
    ParseInt64(cells[0], &index);
    s.done[static_cast<std::size_t>(index)] = true;
    ++s.report.ran;
    ++done_;
    if (cells[cells.size() - 2] != "ok") ++failed_;
  }

  void Progress(bool final) {
    if (options_.progress == nullptr || total_ == 0) return;
    const auto now = Clock::now();
    if (!final && now - last_progress_ < std::chrono::milliseconds(250)) return;
    last_progress_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
    char buf[200];
    if (final) {
      std::snprintf(buf, sizeof buf, "\r%lld/%lld episodes, %.2f episodes/s, %.1f s, %lld failed\x1b[K\n",
                    static_cast<long long>(done_), static_cast<long long>(total_), rate, elapsed,
                    static_cast<long long>(failed_));
    } else {
      const double eta = rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
      std::snprintf(buf, sizeof buf,
                    "\r%lld/%lld episodes (%.0f %%), %.2f episodes/s, ETA %d min %02d s, %lld failed\x1b[K",
                    static_cast<long long>(done_), static_cast<long long>(total_),
                    100.0 * static_cast<double>(done_) / static_cast<double>(total_), rate,
                    static_cast<int>(eta) / 60, static_cast<int>(eta) % 60,
                    static_cast<long long>(failed_));
    }
    *options_.progress << buf << std::flush;
  }

  std::vector<CellState>& cells_;
  const BatchOptions& options_;
  std::deque<Task> pending_;
  int jobs_;
  std::vector<Worker> workers_;
  std::int64_t total_{0};
  std::int64_t done_{0};
  std::int64_t failed_{0};
  Clock::time_point start_;
  Clock::time_point last_progress_;
};

// ---------------------------------------------------------------- final files

void FinalizeCell(CellState* s, const BatchOptions& options, int jobs) {
  if (s->fd >= 0) {
    ::close(s->fd);
    s->fd = -1;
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
  for (const auto& [index, k] : order) text += lines[k] + "\n";
  WriteFileAtomic(EpisodeCsvPath(*s), text);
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
  WriteFileAtomic(s->cell->out_dir + "/manifest.json",
                  CellManifest(*s, options, jobs, true).dump(2) + "\n");
  // telemetry of episodes cut short by a kill
  const std::string tdir = s->cell->out_dir + "/telemetry";
  std::error_code ec;
  if (fs::is_directory(tdir, ec)) {
    for (const auto& entry : fs::directory_iterator(tdir, ec)) {
      if (entry.path().extension() == ".partial") fs::remove(entry.path(), ec);
    }
  }
}

nlohmann::ordered_json SummaryToJson(const Summary& s) {
  nlohmann::ordered_json j;
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  j["count"] = s.count;
  j["mean"] = num(s.mean);
  j["std"] = num(s.stddev);
  j["min"] = num(s.min);
  j["p5"] = num(s.p5);
  j["p50"] = num(s.p50);
  j["p95"] = num(s.p95);
  j["max"] = num(s.max);
  j["ci95"] = {num(s.mean_ci.lo), num(s.mean_ci.hi)};
  j["ci_method"] = "student_t";
  return j;
}

}  // namespace





// ---------------------------------------------------------------- public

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
    return FormatRow(task.index, EpisodeSeed(options.seed, static_cast<std::uint64_t>(task.index)), {},
                     s.cell->scenario.randomizer.entries().size(), nullptr, kStatusError, e.what());
  }
}

int AvailableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}



std::vector<double> EpisodeTable::OkValues(const std::string& metric) const {
  const auto it = std::find(metric_names.begin(), metric_names.end(), metric);
  if (it == metric_names.end()) throw std::invalid_argument("no metric '" + metric + "'");
  const std::vector<double>& column = metrics[static_cast<std::size_t>(it - metric_names.begin())];
  std::vector<double> out(column.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t r = 0; r < column.size(); ++r) {
    if (status[r] == "ok") out[r] = column[r];
  }
  return out;
}

std::int64_t EpisodeTable::failures() const {
  return static_cast<std::int64_t>(
      std::count_if(status.begin(), status.end(), [](const std::string& s) { return s != "ok"; }));
}

EpisodeTable ReadEpisodeTable(const std::string& path) {
  const std::vector<std::string> lines = CompleteLines(ReadFileText(path));
  if (lines.empty()) throw std::runtime_error(path + ": empty");
  const std::vector<std::string> header = CsvSplit(lines[0]);
  if (header.size() < 4 || header[0] != "index" || header[1] != "seed" ||
      header[header.size() - 2] != "status" || header.back() != "reason") {
    throw std::runtime_error(path + ": not an episodes.csv header");
  }
  EpisodeTable t;
  const std::vector<std::string> metric_names = MetricNames();
  std::vector<std::size_t> metric_cols;
  std::vector<std::size_t> drawn_cols;
  for (std::size_t c = 2; c + 2 < header.size(); ++c) {
    if (std::find(metric_names.begin(), metric_names.end(), header[c]) != metric_names.end()) {
      t.metric_names.push_back(header[c]);
      metric_cols.push_back(c);
    } else {
      t.drawn_keys.push_back(header[c]);
      drawn_cols.push_back(c);
    }
  }
  t.metrics.resize(metric_cols.size());
  t.drawn.resize(drawn_cols.size());
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> cells = CsvSplit(lines[k]);
    if (cells.size() != header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(k + 1) + ": wrong number of cells");
    }
    std::int64_t index = 0;
    std::uint64_t seed = 0;
    if (!ParseInt64(cells[0], &index) || !ParseUint64(cells[1], &seed)) {
      throw std::runtime_error(path + ":" + std::to_string(k + 1) + ": bad index or seed");
    }
    t.index.push_back(index);
    t.seed.push_back(seed);
    t.status.push_back(cells[header.size() - 2]);
    t.reason.push_back(cells.back());
    for (std::size_t m = 0; m < metric_cols.size(); ++m) {
      const std::string& v = cells[metric_cols[m]];
      t.metrics[m].push_back(v.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(v));
    }
    for (std::size_t d = 0; d < drawn_cols.size(); ++d) t.drawn[d].push_back(cells[drawn_cols[d]]);
  }
  return t;
}

BatchSummary SummarizeTable(const EpisodeTable& table) {
  BatchSummary s;
  s.episodes = static_cast<std::int64_t>(table.index.size());
  s.failures = table.failures();
  s.failure_ci = WilsonInterval(s.failures, s.episodes, 0.95);
  std::map<std::string, std::int64_t> counts;
  for (const std::string& st : table.status) ++counts[st];
  s.status_counts.assign(counts.begin(), counts.end());
  for (const std::string& m : table.metric_names) s.metrics.emplace_back(m, Summarize(table.OkValues(m)));
  for (std::size_t d = 0; d < table.drawn_keys.size(); ++d) {
    std::vector<double> values;
    bool numeric = true;
    for (const std::string& v : table.drawn[d]) {
      if (v.empty()) continue;
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end != v.c_str() + v.size()) {
        numeric = false;
        break;
      }
      values.push_back(x);
    }
    if (numeric) s.drawn.emplace_back(table.drawn_keys[d], Summarize(values));
  }
  return s;
}

std::string SummaryJson(const BatchSummary& summary, std::uint64_t master_seed) {
  nlohmann::ordered_json j;
  j["episodes"] = summary.episodes;
  j["master_seed"] = master_seed;
  nlohmann::ordered_json counts = nlohmann::ordered_json::object();
  for (const auto& [k, v] : summary.status_counts) counts[k] = v;
  j["status_counts"] = counts;
  j["failures"] = summary.failures;
  j["failure_rate"] = summary.episodes > 0 ? static_cast<double>(summary.failures) /
                                                 static_cast<double>(summary.episodes)
                                           : 0.0;
  j["failure_rate_ci95"] = {summary.failure_ci.lo, summary.failure_ci.hi};
  j["failure_ci_method"] = "wilson";
  j["metrics_over"] = "episodes with status ok";
  nlohmann::ordered_json metrics;
  for (const auto& [name, s] : summary.metrics) {
    nlohmann::ordered_json m;
    m["unit"] = MetricUnit(name);
    m.update(SummaryToJson(s));
    metrics[name] = m;
  }
  j["metrics"] = metrics;
  nlohmann::ordered_json drawn = nlohmann::ordered_json::object();
  for (const auto& [name, s] : summary.drawn) drawn[name] = SummaryToJson(s);
  j["drawn"] = drawn;
  return j.dump(2) + "\n";
}

void WriteBatchSummary(const std::string& dir, const BatchSummary& summary,
                       std::uint64_t master_seed, const std::string& name,
                       const std::string& controller,
                       const std::vector<std::pair<std::string, std::string>>& labels) {
  WriteFileAtomic(dir + "/summary.json", SummaryJson(summary, master_seed));
  std::string title = name + ", controller " + controller;
  for (const auto& [k, v] : labels) title += ", " + k + " = " + v;
  WriteFileAtomic(dir + "/summary.md", SummaryMarkdown(summary, title));
}

std::string SummaryMarkdown(const BatchSummary& summary, const std::string& title) {
  std::ostringstream md;
  md << "# " << title << "\n\n";
  const double rate = summary.episodes > 0 ? static_cast<double>(summary.failures) /
                                                 static_cast<double>(summary.episodes)
                                           : 0.0;
  md << summary.episodes << " episodes, " << summary.failures << " failed: failure rate "
     << FormatMeanCI(100.0 * rate,
                     {100.0 * summary.failure_ci.lo, 100.0 * summary.failure_ci.hi, 0.95}, 3)
     << " % (95 % Wilson interval). Statuses:";
  for (const auto& [k, v] : summary.status_counts) md << " " << k << " " << v << ";";
  md << "\n\nMetrics over the ok episodes: mean [95 % confidence interval of the mean, Student t], "
        "standard deviation and percentiles.\n\n";
  md << "| metric | unit | mean [95 % CI] | std | min | p5 | p50 | p95 | max |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&md](const std::string& name, const std::string& unit_in, const Summary& s) {
    std::string unit = unit_in;
    double scale = 1.0;
    if (unit == "m") {
      unit = "mm";
      scale = 1e3;
    } else if (unit == "rad") {
      unit = "deg";
      scale = 180.0 / M_PI;
    }
    const auto f = [scale](double v) { return FormatSignificant(v * scale, 4); };
    md << "| " << name << " | " << unit << " | "
       << FormatMeanCI(s.mean * scale, {s.mean_ci.lo * scale, s.mean_ci.hi * scale, 0.95}, 4)
       << " | " << f(s.stddev) << " | " << f(s.min) << " | " << f(s.p5) << " | " << f(s.p50)
       << " | " << f(s.p95) << " | " << f(s.max) << " |\n";
  };
  for (const auto& [name, s] : summary.metrics) row(name, MetricUnit(name), s);
  if (!summary.drawn.empty()) {
    md << "\nDrawn parameters (all episodes):\n\n"
          "| parameter | unit | mean [95 % CI] | std | min | p5 | p50 | p95 | max |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [name, s] : summary.drawn) {
      const Param* p = ParamTable::Scenario().Find(name);
      row(name, p != nullptr ? p->unit : std::string(), s);
    }
  }
  return md.str();
}

BatchReport RunBatches(std::vector<BatchCell>& cells, const BatchOptions& options) {
  if (options.episodes < 1) {
    throw InputError("--episodes " + std::to_string(options.episodes) + ": expected an integer >= 1");
  }
  if (options.jobs < 0 || options.jobs > 4096) {
    throw InputError("--jobs " + std::to_string(options.jobs) +
                     ": expected an integer in [1, 4096] (0 or none: every core)");
  }
  if (options.shard_count >= 1 &&
      (options.shard_index < 0 || options.shard_index >= options.shard_count)) {
    throw InputError("--shard " + ShardText(options) + ": expected K/N with 1 <= K <= N");
  }
  const auto start = Clock::now();
  // every check before anything is written
  std::vector<CellState> states;
  states.reserve(cells.size());
  for (BatchCell& c : cells) states.push_back(PrepareCell(&c, options));
  std::deque<Task> tasks;
  for (std::size_t c = 0; c < states.size(); ++c) {
    for (std::int64_t i = 0; i < options.episodes; ++i) {
      if (!states[c].done[static_cast<std::size_t>(i)] && InShard(options, i)) tasks.push_back({c, i});
    }
  }
  const int jobs = std::max(1, std::min<int>(options.jobs > 0 ? options.jobs : AvailableCores(),
                                             static_cast<int>(std::min<std::size_t>(tasks.size(), 1u << 20))));
  for (CellState& s : states) OpenCell(&s, options, jobs);

  // a worker that dies must not kill the parent with SIGPIPE
  struct sigaction ignore {};
  struct sigaction previous {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGPIPE, &ignore, &previous);
  try {
    if (options.executor) {
      std::vector<BatchTask> list;
      for (const Task& t : tasks) list.push_back({t.cell, t.index});
      options.executor(
          list, [&](const BatchTask& t) { return RunBatchTask(cells, options, t); },
          [&](const BatchTask& t, const std::string& row) {
            CellState& s = states[t.cell];
            WriteAll(s.fd, row + "\n");
            s.done[static_cast<std::size_t>(t.index)] = true;
            ++s.report.ran;
          });
    } else {
      Pool pool(states, options, std::move(tasks), jobs);
      pool.Run();
    }
  } catch (...) {
    ::sigaction(SIGPIPE, &previous, nullptr);
    for (CellState& s : states) {
      if (s.fd >= 0) ::close(s.fd);
    }
    throw;
  }
  ::sigaction(SIGPIPE, &previous, nullptr);

  BatchReport report;
  report.jobs = jobs;
  for (CellState& s : states) {
    FinalizeCell(&s, options, jobs);
    report.cells.push_back(s.report);
  }
  report.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace deltabench::bench
