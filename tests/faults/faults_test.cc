// The fault-injection suite: the deltabench command as the disk, the clock and other
// processes treat it. Each test runs the binary, injects one fault (a failing write, fsync
// or rename through tests/faults/fault_shim.c, a SIGKILL at a rename, a worker killed from
// outside, a controller that loops, crashes or exits, a second command on the same
// directory, a directory of another kind or of another sweep or batch, a re-run over an
// earlier run) and asserts the exit code, that the message
// names the file, that nothing under a final name is incomplete, and the final bytes after
// the command that finishes the job.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Files = std::map<std::string, std::string>;  // relative path -> bytes

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh directory for one case (absolute), removed first if an earlier run left it.
fs::path FreshDir(const std::string& name) {
  const fs::path dir =
      fs::absolute(fs::path(::testing::TempDir()) / "faults" / std::to_string(::getpid()) / name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// The config files of the repository, by absolute path (the command runs elsewhere).
std::string Config(const std::string& name) { return fs::absolute("configs/" + name).string(); }

struct Result {
  int code{-1};   ///< exit status, or -1 when killed by a signal
  int signal{0};  ///< the signal that ended it
  std::string out, err;
  std::string Text() const {
    return "exit " + std::to_string(code) + " signal " + std::to_string(signal) + "\n--- stdout\n" +
           out + "--- stderr\n" + err;
  }
};

/// A deltabench process started in `cwd` with `env` added to the environment.
class Command {
 public:
  Command(const std::vector<std::string>& args, const fs::path& cwd,
          const std::vector<std::string>& env = {}) {
    static int serial = 0;
    const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(++serial);
    out_path_ = fs::temp_directory_path() / ("dbfault_out_" + tag);
    err_path_ = fs::temp_directory_path() / ("dbfault_err_" + tag);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      const int out = ::open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, 1);
      ::dup2(err, 2);
      const int null = ::open("/dev/null", O_RDONLY);
      ::dup2(null, 0);
      if (::chdir(cwd.c_str()) != 0) ::_exit(126);
      for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
      std::vector<char*> argv;
      std::string binary = DELTABENCH_BINARY;
      argv.push_back(binary.data());
      std::vector<std::string> copy = args;
      for (std::string& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(binary.c_str(), argv.data());
      ::_exit(127);
    }
  }
  Command(const Command&) = delete;
  Command& operator=(const Command&) = delete;
  ~Command() {
    if (pid_ > 0 && !waited_) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::error_code ec;
    fs::remove(out_path_, ec);
    fs::remove(err_path_, ec);
  }

  [[nodiscard]] pid_t pid() const { return pid_; }

  /// Waits for the end (at most `timeout_s`, then kills the process group).
  Result Wait(double timeout_s = 120.0) {
    Result r;
    int status = 0;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      const pid_t done = ::waitpid(pid_, &status, WNOHANG);
      if (done == pid_) break;
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(-pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        r.err = "(killed by the test after " + std::to_string(timeout_s) + " s)\n";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    waited_ = true;
    ::kill(-pid_, SIGKILL);  // what it left behind (workers die with it anyway)
    if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = Slurp(out_path_);
    r.err += Slurp(err_path_);
    return r;
  }

 private:
  pid_t pid_{-1};
  bool waited_{false};
  fs::path out_path_, err_path_;
};

Result Deltabench(const std::vector<std::string>& args, const fs::path& cwd,
                  const std::vector<std::string>& env = {}, double timeout_s = 120.0) {
  Command c(args, cwd, env);
  return c.Wait(timeout_s);
}

/// Every regular file under `dir` but the directory lock, by relative path.
Files ReadTree(const fs::path& dir) {
  Files files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == ".lock") continue;
    files[fs::relative(e.path(), dir).string()] = Slurp(e.path());
  }
  return files;
}

bool IsTemporary(const std::string& path) { return path.find(".partial") != std::string::npos; }

/// The fault shim's environment: the N-th `op` on a path matching `pattern` gets `action`.
std::vector<std::string> Fault(const std::string& op, const std::string& pattern, long nth,
                               const std::string& action, const std::string& log = "") {
  std::vector<std::string> env = {std::string("LD_PRELOAD=") + DELTABENCH_FAULT_SHIM,
                                  "DBFAULT_OP=" + op, "DBFAULT_PATH=" + pattern,
                                  "DBFAULT_NTH=" + std::to_string(nth), "DBFAULT_ACTION=" + action};
  if (!log.empty()) env.push_back("DBFAULT_LOG=" + log);
  return env;
}

/// The calls `op` on paths matching `pattern` that `args` makes, as the shim logs them
/// ("OP PATH" lines), from a run without a fault.
std::vector<std::string> Calls(const std::vector<std::string>& args, const std::string& op,
                               const std::string& pattern, const std::string& name) {
  const fs::path dir = FreshDir(name);
  const std::string log = (dir / "calls.log").string();
  const Result r = Deltabench(args, dir, Fault(op, pattern, 0, "ENOSPC", log));
  EXPECT_EQ(r.code, 0) << r.Text();
  std::vector<std::string> lines;
  std::istringstream in(Slurp(log));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// A manifest without what differs between invocations of the same job (its command line).
std::string ManifestCore(const std::string& text) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  j.erase("command_line");
  return j.dump(2);
}

/// Expects `files` (what a command left) to hold nothing incomplete under a final name:
/// each final file is byte-identical to the reference's, except the batch's append file
/// and incomplete manifest, whose contents are checked as such; no temporary is named.
void ExpectNothingHalfWritten(const Files& files, const Files& reference, const std::string& what) {
  for (const auto& [path, bytes] : files) {
    if (IsTemporary(path)) continue;  // not a final name
    const auto ref = reference.find(path);
    ASSERT_NE(ref, reference.end()) << what << ": unexpected file " << path;
    const std::string name = fs::path(path).filename().string();
    if (name == "manifest.json") {
      const nlohmann::json m = nlohmann::json::parse(bytes);                     // complete JSON
      if (m.contains("complete") && !m["complete"].get<bool>()) continue;        // marked so
      if (m.contains("batch") && !m["batch"]["complete"].get<bool>()) continue;  // marked so
      EXPECT_EQ(ManifestCore(bytes), ManifestCore(ref->second)) << what << ": " << path;
      continue;
    }
    if (name == "episodes.csv") {
      // while a batch runs: its header and complete rows of the reference (or rows of the
      // bench's failures, flown again by --resume); a last line cut by a kill is dropped
      std::set<std::string> ref_lines;
      std::istringstream rin(ref->second);
      for (std::string l; std::getline(rin, l);) ref_lines.insert(l);
      std::istringstream in(bytes);
      for (std::string l; std::getline(in, l);) {
        if (in.eof() && bytes.back() != '\n') break;
        const bool bench =
            l.find(",bench_error,") != std::string::npos || l.find(",killed,") != std::string::npos;
        EXPECT_TRUE(ref_lines.count(l) || bench) << what << ": episodes.csv line " << l;
      }
      continue;
    }
    EXPECT_EQ(bytes, ref->second) << what << ": " << path << " is not the complete file";
  }
}

/// Expects `files` to be the reference, byte for byte (manifests without the command line),
/// and no temporary left.
void ExpectSameFiles(const Files& files, const Files& reference, const std::string& what) {
  std::set<std::string> names, ref_names;
  for (const auto& [p, b] : files) names.insert(p);
  for (const auto& [p, b] : reference) ref_names.insert(p);
  EXPECT_EQ(names, ref_names) << what;
  for (const auto& [path, bytes] : files) {
    const auto ref = reference.find(path);
    if (ref == reference.end()) continue;
    if (path.size() >= 13 && path.compare(path.size() - 13, 13, "manifest.json") == 0) {
      EXPECT_EQ(ManifestCore(bytes), ManifestCore(ref->second)) << what << ": " << path;
    } else {
      EXPECT_TRUE(bytes == ref->second) << what << ": " << path << " differs";
    }
  }
}

// ------------------------------------------------------------------ the jobs under test

std::vector<std::string> RunArgs() {
  return {"run",   Config("hover_arm_payload.ini"), "--duration", "1",
          "--set", "episode.settle_time=0.5",       "--out",      "out"};
}

std::vector<std::string> BatchArgs() {
  return {"batch",       Config("hover_arm_payload.ini"),
          "--episodes",  "3",
          "--jobs",      "1",
          "--seed",      "7",
          "--set",       "episode.duration=1",
          "--set",       "episode.settle_time=0.5",
          "--randomize", "payload.mass=uniform(0.1, 0.3)",
          "--telemetry", "all",
          "--quiet",     "--out",
          "out"};
}

std::vector<std::string> With(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

const Files& Reference(const std::string& name, const std::vector<std::string>& args) {
  static std::map<std::string, Files> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  const fs::path dir = FreshDir("reference_" + name);
  const Result r = Deltabench(args, dir);
  EXPECT_EQ(r.code, 0) << r.Text();
  return cache[name] = ReadTree(dir / "out");
}

// the name of the file a shim-logged call is on, as the command's message names it: a
// rename's destination ("rename /x/out/summary.json" -> "summary.json"), a write's or
// fsync's temporary without its suffix ("write /x/out/summary.json.partial" ->
// "summary.json"; the last suffix only: a temporary's own temporary names the temporary);
// "" for a call on a directory (a flush, run's staging directory and its swap)
std::string FinalName(const std::string& logged) {
  const std::string op = logged.substr(0, logged.find(' '));
  std::string name = fs::path(logged.substr(logged.find(' ') + 1)).filename().string();
  if (name == "out" || name == "out.partial") return "";
  if (op == "rename") return name;
  const auto partial = name.rfind(".partial");
  if (partial == std::string::npos) return "";
  name.resize(partial);
  return name;
}

// ------------------------------------------------------------------ failing writes

/// Whether `files` are `reference`, byte for byte (manifests without the command line).
bool SameSet(const Files& files, const Files& reference) {
  if (files.size() != reference.size()) return false;
  for (const auto& [path, bytes] : files) {
    const auto ref = reference.find(path);
    if (ref == reference.end()) return false;
    const bool manifest = fs::path(path).filename() == "manifest.json";
    if (manifest ? ManifestCore(bytes) != ManifestCore(ref->second) : bytes != ref->second) {
      return false;
    }
  }
  return true;
}

std::string Names(const Files& files) {
  std::string text;
  for (const auto& [path, bytes] : files) text += path + " ";
  return text;
}

/// Copies the files `files` into `dir` (an earlier command's outputs).
void PlantFiles(const Files& files, const fs::path& dir) {
  for (const auto& [path, bytes] : files) {
    fs::create_directories((dir / path).parent_path());
    std::ofstream(dir / path, std::ios::binary) << bytes;
  }
}

// `run` into a directory holding an earlier run's record: every write, fsync and rename of
// its outputs fails once, in turn: exit 1 with the file and the reason named, and the
// directory holds the earlier record whole or the new one whole (the new set is written
// beside it and swapped in), never a mix, an empty directory or a temporary.
TEST(FaultsTest, RunReportsEveryFailedWriteAndLeavesNothingHalfWritten) {
  const Files& reference = Reference("run", RunArgs());
  const Files& earlier = Reference("run_earlier", With(RunArgs(), {"--seed", "3"}));
  ASSERT_EQ(reference.size(), 3u);
  ASSERT_FALSE(SameSet(reference, earlier));
  int cases = 0;
  for (const auto& [op, action, reason] :
       std::vector<std::array<std::string, 3>>{{"write", "ENOSPC", "No space left on device"},
                                               {"fsync", "EIO", "Input/output error"},
                                               {"rename", "EIO", "Input/output error"}}) {
    const std::vector<std::string> calls = Calls(RunArgs(), op, "*/out*", "run_calls_" + op);
    ASSERT_GE(calls.size(), 3u) << op;
    for (std::size_t n = 1; n <= calls.size(); ++n) {
      const std::string what = "run, " + op + " #" + std::to_string(n) + " (" + calls[n - 1] + ")";
      const fs::path dir = FreshDir("run_" + op + std::to_string(n));
      PlantFiles(earlier, dir / "out");
      const Result r =
          Deltabench(RunArgs(), dir, Fault(op, "*/out*", static_cast<long>(n), action));
      EXPECT_EQ(r.code, 1) << what << "\n" << r.Text();
      EXPECT_NE(r.err.find("cannot write '"), std::string::npos) << what << "\n" << r.err;
      EXPECT_NE(r.err.find(reason), std::string::npos) << what << "\n" << r.err;
      if (!FinalName(calls[n - 1]).empty()) {
        EXPECT_NE(r.err.find(FinalName(calls[n - 1]) + "'"), std::string::npos) << what << "\n"
                                                                                << r.err;
      }
      const Files left = ReadTree(dir / "out");
      EXPECT_TRUE(SameSet(left, earlier) || SameSet(left, reference))
          << what << ": out holds neither record whole: " << Names(left);
      EXPECT_FALSE(fs::exists(dir / "out.partial")) << what << ": the new set left beside";
      ++cases;
    }
  }
  std::printf("%d failing writes, fsyncs and renames of run over an earlier run\n", cases);
}

// `batch`: every write, fsync and rename of its outputs (the parent's episodes.csv,
// summary and manifest, the workers' telemetry) fails once, in turn: exit 1 naming the
// file, nothing incomplete under a final name; the same command with --resume then
// finishes the batch byte-identical to an uninterrupted one.
TEST(FaultsTest, BatchReportsEveryFailedWriteAndResumesToTheSameBytes) {
  const Files& reference = Reference("batch", BatchArgs());
  ASSERT_TRUE(reference.count("summary.json") && reference.count("telemetry/000002.csv"));
  int cases = 0;
  for (const auto& [op, action] : std::vector<std::array<std::string, 2>>{
           {"write", "ENOSPC"}, {"fsync", "EIO"}, {"rename", "EDQUOT"}}) {
    const std::vector<std::string> calls = Calls(BatchArgs(), op, "*/out*", "batch_calls_" + op);
    ASSERT_GE(calls.size(), 6u) << op;
    for (std::size_t n = 1; n <= calls.size(); ++n) {
      const std::string what =
          "batch, " + op + " #" + std::to_string(n) + " (" + calls[n - 1] + ")";
      const fs::path dir = FreshDir("batch_" + op + std::to_string(n));
      const Result r =
          Deltabench(BatchArgs(), dir, Fault(op, "*/out*", static_cast<long>(n), action));
      EXPECT_EQ(r.code, 1) << what << "\n" << r.Text();
      EXPECT_NE(r.err.find("cannot write '"), std::string::npos) << what << "\n" << r.err;
      if (!FinalName(calls[n - 1]).empty()) {
        EXPECT_NE(r.err.find(FinalName(calls[n - 1]) + "'"), std::string::npos) << what << "\n"
                                                                                << r.err;
      }
      ExpectNothingHalfWritten(ReadTree(dir / "out"), reference, what);
      const Result resumed = Deltabench(With(BatchArgs(), {"--resume"}), dir);
      EXPECT_EQ(resumed.code, 0) << what << ", then --resume\n" << resumed.Text();
      ExpectSameFiles(ReadTree(dir / "out"), reference, what + ", then --resume");
      ++cases;
    }
  }
  std::printf("%d failing writes, fsyncs and renames of batch, each resumed\n", cases);
}

// ------------------------------------------------------------------ kills

// A SIGKILL right before and right after every rename of a batch (each file taking its
// name, the parent's and the workers'), then what docs/cluster.md's Slurm script does:
// --resume when there is a manifest.json, else the plain command. The result is the
// uninterrupted batch, byte for byte.
TEST(FaultsTest, BatchKilledAtEveryRenameFinishesToTheSameBytes) {
  const Files& reference = Reference("batch", BatchArgs());
  const std::vector<std::string> renames = Calls(BatchArgs(), "rename", "*/out*", "kill_calls");
  ASSERT_GE(renames.size(), 6u);
  int cases = 0;
  for (const std::string mode : {"kill", "kill-after"}) {
    for (std::size_t n = 1; n <= renames.size(); ++n) {
      const std::string what =
          mode + " at rename #" + std::to_string(n) + " (" + renames[n - 1] + ")";
      const fs::path dir = FreshDir("kill_" + mode + std::to_string(n));
      const Result killed =
          Deltabench(BatchArgs(), dir, Fault("rename", "*/out*", static_cast<long>(n), mode));
      const bool worker = renames[n - 1].find("/telemetry/") != std::string::npos;
      if (worker) {
        // a worker killed from outside: its episode is lost to the machine, the rest runs
        EXPECT_EQ(killed.code, 1) << what << "\n" << killed.Text();
        EXPECT_NE(killed.err.find("killed 1"), std::string::npos) << what << "\n" << killed.err;
      } else {
        EXPECT_EQ(killed.signal, SIGKILL) << what << "\n" << killed.Text();
      }
      ExpectNothingHalfWritten(ReadTree(dir / "out"), reference, what);
      const bool has_manifest = fs::exists(dir / "out" / "manifest.json");
      const Result again =
          Deltabench(has_manifest ? With(BatchArgs(), {"--resume"}) : BatchArgs(), dir);
      EXPECT_EQ(again.code, 0) << what << ", then " << (has_manifest ? "--resume" : "plain") << "\n"
                               << again.Text();
      ExpectSameFiles(ReadTree(dir / "out"), reference, what + ", then the Slurm script");
      ++cases;
    }
  }
  std::printf("%d kill points of batch, each finished\n", cases);
}

// Waits until `pid` has a batch worker (a child process named db-worker, not the short-lived
// one that checks the plug-in at load; or another `name`) and returns it (-1 after 30 s).
pid_t WaitForChild(pid_t pid, const std::string& name = "db-worker") {
  for (int i = 0; i < 3000; ++i) {
    std::istringstream in(
        Slurp("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children"));
    pid_t child = -1;
    while (in >> child) {
      if (Slurp("/proc/" + std::to_string(child) + "/comm") == name + "\n") return child;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

std::vector<std::string> LoopBatchArgs(const std::string& episodes) {
  return {"batch",
          Config("hover_arm_payload.ini"),
          "--controller-plugin",
          DELTABENCH_BROKEN_LOOP,
          "--episodes",
          episodes,
          "--jobs",
          "1",
          "--set",
          "episode.duration=1",
          "--set",
          "episode.settle_time=0.5",
          "--quiet",
          "--out",
          "out"};
}

// A worker killed from outside mid-episode (as the OOM killer does): the episode is
// "killed", not a result; the batch says so (exit 1) and --resume flies it again, to the
// bytes of a batch that was never disturbed.
TEST(FaultsTest, WorkerKilledFromOutsideIsFlownAgainByResume) {
  const fs::path dir = FreshDir("worker_killed");
  const fs::path hold = dir / "hold";
  std::ofstream(hold) << "held\n";
  const std::vector<std::string> env = {"DELTABENCH_TEST_HOLD=" + hold.string()};
  Command batch(LoopBatchArgs("3"), dir, env);
  const pid_t worker = WaitForChild(batch.pid());
  ASSERT_GT(worker, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // mid-episode, held
  ::kill(worker, SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  fs::remove(hold);
  const Result r = batch.Wait();
  EXPECT_EQ(r.code, 1) << r.Text();
  EXPECT_NE(r.err.find("killed 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  const std::string csv = Slurp(dir / "out" / "episodes.csv");
  EXPECT_NE(csv.find(",killed,\"worker process killed by signal 9"), std::string::npos) << csv;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));

  const Result resumed = Deltabench(With(LoopBatchArgs("3"), {"--resume"}), dir, env);
  EXPECT_EQ(resumed.code, 0) << resumed.Text();
  EXPECT_NE(resumed.out.find("(1 run now, 2 resumed)"), std::string::npos) << resumed.out;
  const fs::path undisturbed = FreshDir("worker_undisturbed");
  ASSERT_EQ(Deltabench(LoopBatchArgs("3"), undisturbed, env).code, 0);
  ExpectSameFiles(ReadTree(dir / "out"), ReadTree(undisturbed / "out"), "killed worker, resumed");
}

// ------------------------------------------------------------------ controllers that misbehave

// A controller that never returns: `batch` stops each episode at --episode-timeout and
// records "timeout" (a result of the flight, kept by --resume); `run` stops with exit 1
// and a message, its directory holding the earlier run's record as it was.
TEST(FaultsTest, LoopingControllerIsStoppedAtTheEpisodeTimeout) {
  const fs::path dir = FreshDir("looping");
  const auto start = std::chrono::steady_clock::now();
  const Result b = Deltabench(With(LoopBatchArgs("2"), {"--episode-timeout", "1"}), dir, {}, 60.0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(b.code, 0) << b.Text();
  EXPECT_LT(seconds, 20.0);
  const std::string csv = Slurp(dir / "out" / "episodes.csv");
  EXPECT_NE(csv.find(",timeout,the episode ran past its time limit of 1 s"), std::string::npos)
      << csv;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["status_counts"]["timeout"], 2) << summary.dump();
  const Result resumed =
      Deltabench(With(LoopBatchArgs("2"), {"--episode-timeout", "1", "--resume"}), dir);
  EXPECT_EQ(resumed.code, 0) << resumed.Text();
  EXPECT_NE(resumed.out.find("(0 run now, 2 resumed)"), std::string::npos) << resumed.out;

  const fs::path run_dir = FreshDir("looping_run");
  ASSERT_EQ(Deltabench({"run", Config("hover_arm_payload.ini"), "--duration", "1", "--out", "out"},
                       run_dir)
                .code,
            0);  // an earlier run's record, which the stopped run leaves whole
  const Files earlier = ReadTree(run_dir / "out");
  const Result r = Deltabench(
      {"run", Config("hover_arm_payload.ini"), "--controller-plugin", DELTABENCH_BROKEN_LOOP,
       "--duration", "1", "--episode-timeout", "1", "--out", "out"},
      run_dir, {}, 60.0);
  EXPECT_EQ(r.code, 1) << r.Text();
  EXPECT_NE(r.err.find("did not finish within its time limit of 1 s"), std::string::npos) << r.err;
  EXPECT_TRUE(SameSet(ReadTree(run_dir / "out"), earlier)) << "the earlier record changed";
  EXPECT_FALSE(fs::exists(run_dir / "out.partial")) << "the new set left beside";
}

// A controller that crashes (SIGSEGV, abort()) or ends the process (exit(0)) in a batch
// worker: the episode is "crashed", a result (kept by --resume, flown again by --retry-failed).
TEST(FaultsTest, CrashingAndExitingControllersAreRowsOfTheBatch) {
  for (const auto& [plugin, reason] : std::vector<std::array<std::string, 2>>{
           {DELTABENCH_BROKEN_SEGV, "worker process killed by signal 11 (Segmentation fault)"},
           {DELTABENCH_BROKEN_EXIT, "worker process exited with status 0"},
           {DELTABENCH_BROKEN_ABORT, "worker process killed by signal 6 (Aborted)"}}) {
    const fs::path dir = FreshDir("crash_" + fs::path(plugin).stem().string());
    const std::vector<std::string> args = {"batch",
                                           Config("hover_arm_payload.ini"),
                                           "--controller-plugin",
                                           plugin,
                                           "--episodes",
                                           "2",
                                           "--jobs",
                                           "1",
                                           "--set",
                                           "episode.duration=1",
                                           "--quiet",
                                           "--out",
                                           "out"};
    const Result r = Deltabench(args, dir);
    EXPECT_EQ(r.code, 0) << r.Text();
    const std::string csv = Slurp(dir / "out" / "episodes.csv");
    EXPECT_NE(csv.find(",crashed," + reason), std::string::npos) << csv;
    const Result kept = Deltabench(With(args, {"--resume"}), dir);
    EXPECT_EQ(kept.code, 0) << kept.Text();
    EXPECT_NE(kept.out.find("(0 run now, 2 resumed)"), std::string::npos) << kept.out;
    const Result retried = Deltabench(With(args, {"--resume", "--retry-failed"}), dir);
    EXPECT_EQ(retried.code, 0) << retried.Text();
    EXPECT_NE(retried.out.find("(2 run now, 0 resumed)"), std::string::npos) << retried.out;
    EXPECT_EQ(Slurp(dir / "out" / "episodes.csv"), csv);
  }
}

// `batch --snapshot-at` flies the first and the worst episode again for their frames, in a
// process of its own: a controller that crashes there costs those frames (a warning), not the
// batch, whose files are complete and whose exit code is that of the batch.
TEST(FaultsTest, CrashingControllerInBatchSnapshotsCostsOnlyTheFrames) {
  const fs::path dir = FreshDir("snapshot_crash");
  const Result r = Deltabench({"batch", Config("hover_arm_payload.ini"), "--controller-plugin",
                               DELTABENCH_BROKEN_SEGV, "--episodes", "1", "--set",
                               "episode.duration=1", "--snapshot-at", "0.2,0.8", "--size",
                               "64x48", "--quiet", "--out", "out"},
                              dir);
  if (r.err.find("rendering unavailable") != std::string::npos) GTEST_SKIP() << r.err;
  EXPECT_EQ(r.code, 0) << r.Text();
  EXPECT_NE(r.err.find("warning: episode 0: no snapshots: the process flying it again was "
                       "killed by signal 11 (Segmentation fault)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(Slurp(dir / "out" / "episodes.csv").find(",crashed,"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(Slurp(dir / "out" / "manifest.json"))["batch"]["complete"]);
}

// The same controllers under `run`: the episode flies in a process of its own, so that its
// crash or exit(0) ends only that process; the command says so and exits 1 (never 0, never
// the signal), and the output directory keeps the earlier run's record, whole.
TEST(FaultsTest, RunReportsCrashingAndExitingControllersAsExit1) {
  for (const auto& [plugin, how] : std::vector<std::array<std::string, 2>>{
           {DELTABENCH_BROKEN_SEGV, "was killed by signal 11 (Segmentation fault)"},
           {DELTABENCH_BROKEN_ABORT, "was killed by signal 6 (Aborted)"},
           {DELTABENCH_BROKEN_EXIT, "exited with status 0 before it finished"}}) {
    const fs::path dir = FreshDir("run_crash_" + fs::path(plugin).stem().string());
    const std::vector<std::string> args = {"run", Config("hover_arm_payload.ini"),
                                           "--duration", "1", "--out", "out"};
    ASSERT_EQ(Deltabench(args, dir).code, 0);  // an earlier, good run in the directory
    const Files earlier = ReadTree(dir / "out");
    ASSERT_EQ(earlier.size(), 3u);
    const Result r = Deltabench(With(args, {"--controller-plugin", plugin}), dir);
    EXPECT_EQ(r.code, 1) << r.Text();
    EXPECT_NE(r.err.find("error: run: episode status crashed: the episode's process " + how),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("nothing written to out"), std::string::npos) << r.err;
    EXPECT_TRUE(SameSet(ReadTree(dir / "out"), earlier))
        << plugin << ": the earlier record changed";
    EXPECT_FALSE(fs::exists(dir / "out.partial")) << plugin << ": the new set left beside";
  }
}

// A plug-in whose code crashes, exits or hangs while it is loaded (a library constructor,
// dbc_create) ends only the process that checks it: `run` and `batch` stop with exit 1 and
// a message naming the plug-in and how its process ended, before anything is written.
TEST(FaultsTest, PluginThatCrashesAtLoadStopsTheCommandWithAMessage) {
  for (const auto& [plugin, how] : std::vector<std::array<std::string, 2>>{
           {DELTABENCH_BROKEN_CREATE_SEGV, "was killed by signal 11 (Segmentation fault)"},
           {DELTABENCH_BROKEN_CTOR_EXIT, "exited with status 0 before it finished"},
           {DELTABENCH_BROKEN_CREATE_LOOP, "did not finish within 1 s (--episode-timeout)"}}) {
    for (const std::string command : {"run", "batch"}) {
      const fs::path dir =
          FreshDir("load_" + command + "_" + fs::path(plugin).stem().string());
      std::vector<std::string> args = {command, Config("hover_arm_payload.ini"),
                                       "--controller-plugin", plugin, "--episode-timeout", "1",
                                       "--out", "out"};
      if (command == "batch") args = With(args, {"--episodes", "2", "--quiet"});
      const Result r = Deltabench(args, dir, {}, 60.0);
      EXPECT_EQ(r.code, 1) << command << " " << plugin << "\n" << r.Text();
      EXPECT_NE(r.err.find("error: " + command + ": controller plug-in '" + plugin +
                           "': the process loading it"),
                std::string::npos)
          << r.err;
      EXPECT_NE(r.err.find(how), std::string::npos) << r.err;
      EXPECT_TRUE(!fs::exists(dir / "out") || ReadTree(dir / "out").empty())
          << command << " " << plugin << ": files written";
    }
  }
}

// A plug-in that behaves at its first call and faults from the second on (crash, exit(0),
// a loop, in dbc_create or in a library constructor): the command checks it at load in one
// process and the episode in another, so its code never runs in the command's own
// process. The command (run, batch, sweep, sensitivity: the check of a design's points)
// stops with exit 1 and a message naming the plug-in and how its process ended, never the
// signal, never exit 0 with nothing written, never a hang.
TEST(FaultsTest, PluginThatFaultsOnlyAtItsSecondCallNeverRunsInTheCommand) {
  for (const auto& [plugin, how] : std::vector<std::array<std::string, 2>>{
           {DELTABENCH_BROKEN_LATE_CREATE_SEGV, "was killed by signal 11 (Segmentation fault)"},
           {DELTABENCH_BROKEN_LATE_CREATE_EXIT, "exited with status 0 before it finished"},
           {DELTABENCH_BROKEN_LATE_CTOR_EXIT, "exited with status 0 before it finished"},
           {DELTABENCH_BROKEN_LATE_CREATE_LOOP, "did not finish within 1 s (--episode-timeout)"}}) {
    for (const std::string command : {"run", "batch", "sweep", "sensitivity"}) {
      const std::string what = command + " " + fs::path(plugin).stem().string();
      const fs::path dir = FreshDir("late_" + command + "_" + fs::path(plugin).stem().string());
      std::vector<std::string> args = {command, Config("hover_arm_payload.ini"),
                                       "--controller-plugin", plugin, "--episode-timeout", "1",
                                       "--out", "out"};
      if (command == "batch") args = With(args, {"--episodes", "2", "--quiet"});
      if (command == "sweep") {
        args = With(args, {"--sweep", "wind.speed=0,1", "--episodes", "1", "--quiet"});
      }
      if (command == "sensitivity") {
        args = With(args, {"--factor", "wind.speed=uniform(0,2)", "--samples", "4", "--quiet"});
      }
      const std::vector<std::string> env = {"DELTABENCH_TEST_COUNT=" + (dir / "calls").string()};
      const Result r = Deltabench(args, dir, env, 60.0);
      EXPECT_EQ(r.code, 1) << what << "\n" << r.Text();
      EXPECT_NE(r.err.find("controller plug-in '" + plugin + "'"), std::string::npos)
          << what << "\n" << r.err;
      EXPECT_NE(r.err.find(how), std::string::npos) << what << "\n" << r.err;
      EXPECT_TRUE(ReadTree(dir / "out").empty()) << what << ": files written";
    }
  }
}

// `snapshot` (stills and --video) flies the episode in a process of its own and renders, in
// the command's process, what that process sends back for each frame: a plug-in that
// crashes, exits or hangs at its second call (dbc_create, a constructor) or in flight
// (dbc_update) ends only that process; the command exits 1 with a message naming the
// plug-in and how its process ended, and writes no frame, no video, no manifest. A plug-in
// that changes the working directory moves no frame.
TEST(FaultsTest, SnapshotFliesThePluginInAProcessOfItsOwn) {
  const auto snapshot = [](const std::string& plugin, bool video) {
    std::vector<std::string> args = {"snapshot",
                                     Config("hover_arm_payload.ini"),
                                     "--set",
                                     "controller.plugin=" + plugin,
                                     "--set",
                                     "controller.name=plugin",
                                     "--set",
                                     "episode.duration=1",
                                     "--size",
                                     "64x48",
                                     "--episode-timeout",
                                     "1",
                                     "--out",
                                     "out"};
    return video ? With(args, {"--snapshot-every", "0.25", "--video", "out/flight.mp4"})
                 : With(args, {"--at", "0.2,0.8"});
  };
  {
    const fs::path dir = FreshDir("snapshot_plugin_chdir");
    const fs::path elsewhere = dir / "elsewhere";
    fs::create_directories(elsewhere);
    const Result r = Deltabench(snapshot(DELTABENCH_BROKEN_CREATE_CHDIR, false), dir,
                                {"DELTABENCH_TEST_CHDIR=" + elsewhere.string()});
    if (r.err.find("rendering unavailable") != std::string::npos) GTEST_SKIP() << r.err;
    EXPECT_EQ(r.code, 0) << r.Text();
    const Files files = ReadTree(dir / "out");
    for (const char* name : {"snapshot_t000.200.png", "snapshot_t000.800.png", "manifest.json"}) {
      EXPECT_TRUE(files.count(name)) << name;
    }
    EXPECT_TRUE(fs::is_empty(elsewhere)) << "frames moved to " << elsewhere;
  }
  for (const auto& [plugin, how] : std::vector<std::array<std::string, 2>>{
           {DELTABENCH_BROKEN_LATE_CREATE_SEGV, "was killed by signal 11 (Segmentation fault)"},
           {DELTABENCH_BROKEN_LATE_CREATE_EXIT, "exited with status 0 before it finished"},
           {DELTABENCH_BROKEN_LATE_CTOR_EXIT, "exited with status 0 before it finished"},
           {DELTABENCH_BROKEN_LATE_CREATE_LOOP, "did not finish within 1 s (--episode-timeout"},
           {DELTABENCH_BROKEN_SEGV, "was killed by signal 11 (Segmentation fault)"},
           {DELTABENCH_BROKEN_EXIT, "exited with status 0 before it finished"},
           {DELTABENCH_BROKEN_LOOP, "did not finish within 1 s (--episode-timeout"}}) {
    for (const bool video : {false, true}) {
      const std::string what =
          std::string(video ? "snapshot --video " : "snapshot ") + fs::path(plugin).stem().string();
      const fs::path dir = FreshDir(std::string("snapshot_") + (video ? "video_" : "") +
                                    fs::path(plugin).stem().string());
      const std::vector<std::string> env = {"DELTABENCH_TEST_COUNT=" + (dir / "calls").string()};
      const Result r = Deltabench(snapshot(plugin, video), dir, env, 60.0);
      if (r.err.find("rendering unavailable") != std::string::npos) GTEST_SKIP() << r.err;
      if (video && r.err.find("ffmpeg is not installed") != std::string::npos) continue;
      EXPECT_EQ(r.code, 1) << what << "\n" << r.Text();
      EXPECT_NE(r.err.find("controller plug-in '" + plugin + "'"), std::string::npos)
          << what << "\n"
          << r.err;
      EXPECT_NE(r.err.find(how), std::string::npos) << what << "\n" << r.err;
      EXPECT_TRUE(ReadTree(dir / "out").empty()) << what << ": files written";
    }
  }
}

/// Every descendant of `pid` (children, their children, ...), from /proc.
std::vector<pid_t> Descendants(pid_t pid) {
  std::vector<pid_t> all;
  std::vector<pid_t> todo = {pid};
  while (!todo.empty()) {
    const pid_t p = todo.back();
    todo.pop_back();
    std::error_code ec;
    for (const auto& task : fs::directory_iterator("/proc/" + std::to_string(p) + "/task", ec)) {
      std::istringstream in(Slurp(task.path() / "children"));
      for (pid_t child = -1; in >> child;) {
        all.push_back(child);
        todo.push_back(child);
      }
    }
  }
  return all;
}

/// The state letter of a process ('R', 'S', 'T', 'Z', ...; 0 when there is none).
char ProcessState(pid_t pid) {
  const std::string stat = Slurp("/proc/" + std::to_string(pid) + "/stat");
  const std::size_t paren = stat.rfind(')');
  return paren == std::string::npos || paren + 2 >= stat.size() ? 0 : stat[paren + 2];
}

/// Whether `pid` has ended (gone, or a zombie nobody reaps), waiting for it up to 10 s.
bool ProcessEnded(pid_t pid) {
  for (int i = 0; i < 1000; ++i) {
    const char state = ProcessState(pid);
    if (state == 0 || state == 'Z' || state == 'X') return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

/// The pids a BROKEN_FORK_SLEEP plug-in wrote to `file`, one a line.
std::vector<pid_t> SleeperPids(const fs::path& file) {
  std::vector<pid_t> pids;
  std::istringstream in(Slurp(file));
  for (pid_t p = -1; in >> p;) pids.push_back(p);
  return pids;
}

// A plug-in that forks a child holding every descriptor of its process (the result pipe
// of a worker or of `run`'s episode process among them): the episodes are results as
// usual (`ok`), the command ends as soon as its processes are done, and the plug-in's
// children are gone with them (each worker and episode process runs in a process group of
// its own, ended with it).
TEST(FaultsTest, PluginThatForksIsOkAndLeavesNoProcessBehind) {
  const fs::path dir = FreshDir("fork_sleep");
  const fs::path pids = dir / "pids";
  const std::vector<std::string> env = {"DELTABENCH_TEST_PIDS=" + pids.string()};
  const Result b = Deltabench({"batch", Config("hover_arm_payload.ini"), "--controller-plugin",
                               DELTABENCH_BROKEN_FORK_SLEEP, "--episodes", "3", "--jobs", "2",
                               "--set", "episode.duration=1", "--episode-timeout", "20",
                               "--quiet", "--out", "out"},
                              dir, env, 60.0);
  EXPECT_EQ(b.code, 0) << b.Text();
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["status_counts"]["ok"], 3) << summary.dump();
  const fs::path run_dir = FreshDir("fork_sleep_run");
  const fs::path run_pids = run_dir / "pids";
  const Result r = Deltabench({"run", Config("hover_arm_payload.ini"), "--controller-plugin",
                               DELTABENCH_BROKEN_FORK_SLEEP, "--duration", "1",
                               "--episode-timeout", "20", "--out", "out"},
                              run_dir, {"DELTABENCH_TEST_PIDS=" + run_pids.string()}, 60.0);
  EXPECT_EQ(r.code, 0) << r.Text();
  EXPECT_NE(r.out.find("status            ok"), std::string::npos) << r.out;
  EXPECT_EQ(ReadTree(run_dir / "out").size(), 3u);
  std::vector<pid_t> sleepers = SleeperPids(pids);
  const std::vector<pid_t> more = SleeperPids(run_pids);
  sleepers.insert(sleepers.end(), more.begin(), more.end());
  EXPECT_GE(sleepers.size(), 5u);  // the checks' processes, the workers', run's
  for (const pid_t p : sleepers) EXPECT_TRUE(ProcessEnded(p)) << "the plug-in's child " << p;
}

// Ctrl-C of the whole command (SIGINT to its process group, as a terminal sends it) ends
// the batch as the signal does, and with it its workers and their children, although each
// worker has a process group of its own.
TEST(FaultsTest, InterruptedBatchLeavesNoProcessBehind) {
  const fs::path dir = FreshDir("interrupted");
  const fs::path hold = dir / "hold";
  std::ofstream(hold) << "held\n";
  const fs::path pids = dir / "pids";
  Command batch({"batch", Config("hover_arm_payload.ini"), "--controller-plugin",
                 DELTABENCH_BROKEN_FORK_SLEEP, "--episodes", "4", "--jobs", "2", "--set",
                 "episode.duration=1", "--quiet", "--out", "out"},
                dir, {"DELTABENCH_TEST_HOLD=" + hold.string(), "DELTABENCH_TEST_PIDS=" + pids.string()});
  ASSERT_GT(WaitForChild(batch.pid()), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the workers hold
  const std::vector<pid_t> processes = Descendants(batch.pid());
  ::kill(-batch.pid(), SIGINT);
  const Result r = batch.Wait(30.0);
  EXPECT_TRUE(r.signal == SIGINT || r.code == 130) << r.Text();
  std::vector<pid_t> all = SleeperPids(pids);
  all.insert(all.end(), processes.begin(), processes.end());
  EXPECT_GE(all.size(), 3u);
  for (const pid_t p : all) EXPECT_TRUE(ProcessEnded(p)) << "process " << p << " left behind";
  fs::remove(hold);
}

// A plug-in that changes the working directory in dbc_create: the command's outputs (and
// its lock) stay where it was asked to put them.
TEST(FaultsTest, PluginThatChangesDirectoryMovesNoOutput) {
  const fs::path dir = FreshDir("chdir");
  const fs::path elsewhere = dir / "elsewhere";
  fs::create_directories(elsewhere);
  const std::vector<std::string> env = {"DELTABENCH_TEST_CHDIR=" + elsewhere.string()};
  const Result b = Deltabench({"batch", Config("hover_arm_payload.ini"), "--controller-plugin",
                               DELTABENCH_BROKEN_CREATE_CHDIR, "--episodes", "2", "--jobs", "1",
                               "--set", "episode.duration=1", "--telemetry", "all", "--quiet",
                               "--out", "out"},
                              dir, env);
  EXPECT_EQ(b.code, 0) << b.Text();
  const Files files = ReadTree(dir / "out");
  for (const char* name : {"manifest.json", "episodes.csv", "summary.json", "telemetry/000000.csv",
                           "telemetry/000001.csv"}) {
    EXPECT_TRUE(files.count(name)) << name;
  }
  const Result r = Deltabench({"run", Config("hover_arm_payload.ini"), "--controller-plugin",
                               DELTABENCH_BROKEN_CREATE_CHDIR, "--duration", "1", "--out",
                               "run_out"},
                              dir, env);
  EXPECT_EQ(r.code, 0) << r.Text();
  EXPECT_EQ(ReadTree(dir / "run_out").size(), 3u);
  EXPECT_TRUE(fs::is_empty(elsewhere)) << "outputs moved to " << elsewhere;
}

// A batch suspended for longer than --episode-timeout (Ctrl-Z, `kill -STOP` of its process
// group, a scheduler stopping every process of the job) and continued: the time it was
// stopped is not the episodes', whose rows are `ok`.
TEST(FaultsTest, SuspendedBatchRecordsHealthyEpisodesAsOk) {
  const fs::path dir = FreshDir("suspended");
  const fs::path hold = dir / "hold";
  std::ofstream(hold) << "held\n";
  Command batch({"batch", Config("hover_arm_payload.ini"), "--controller-plugin",
                 DELTABENCH_BROKEN_LOOP, "--episodes", "4", "--jobs", "2", "--set",
                 "episode.duration=1", "--set", "episode.settle_time=0.5", "--episode-timeout",
                 "5", "--quiet", "--out", "out"},
                dir, {"DELTABENCH_TEST_HOLD=" + hold.string()});
  ASSERT_GT(WaitForChild(batch.pid()), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // mid-episode, held
  const auto pause = std::chrono::milliseconds(6000);  // past the limit of 5 s
  // Ctrl-Z: SIGTSTP to the command's process group; its workers stop with it
  ::kill(-batch.pid(), SIGTSTP);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (const pid_t p : Descendants(batch.pid())) {
    EXPECT_EQ(ProcessState(p), 'T') << "process " << p << " runs on after Ctrl-Z";
  }
  std::this_thread::sleep_for(pause);
  ::kill(-batch.pid(), SIGCONT);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // kill -STOP / -CONT of the command's process group
  ::kill(-batch.pid(), SIGSTOP);
  std::this_thread::sleep_for(pause);
  ::kill(-batch.pid(), SIGCONT);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // a scheduler's suspend: every process of the job
  std::vector<pid_t> job = Descendants(batch.pid());
  job.push_back(batch.pid());
  for (const pid_t p : job) ::kill(p, SIGSTOP);
  std::this_thread::sleep_for(pause);
  for (const pid_t p : job) ::kill(p, SIGCONT);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  fs::remove(hold);
  const Result r = batch.Wait(60.0);
  EXPECT_EQ(r.code, 0) << r.Text();
  const std::string csv = Slurp(dir / "out" / "episodes.csv");
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["status_counts"]["ok"], 4) << csv;
}

// ------------------------------------------------------------------ directories

// A second command on a directory in use stops at once (exit 2, naming the holder's pid)
// and the first finishes as if alone.
TEST(FaultsTest, ConcurrentResumeIsRefusedAndTheFirstFinishes) {
  const fs::path dir = FreshDir("concurrent");
  const fs::path hold = dir / "hold";
  std::ofstream(hold) << "held\n";
  const std::vector<std::string> env = {"DELTABENCH_TEST_HOLD=" + hold.string()};
  Command first(LoopBatchArgs("2"), dir, env);
  ASSERT_GT(WaitForChild(first.pid()), 0);
  const Result second = Deltabench(With(LoopBatchArgs("2"), {"--resume"}), dir, env);
  EXPECT_EQ(second.code, 2) << second.Text();
  EXPECT_NE(second.err.find("out is in use by pid " + std::to_string(first.pid())),
            std::string::npos)
      << second.err;
  const Result run =
      Deltabench({"run", Config("hover_arm_payload.ini"), "--duration", "1", "--out", "out"}, dir);
  EXPECT_EQ(run.code, 2) << run.Text();
  fs::remove(hold);
  const Result r = first.Wait();
  EXPECT_EQ(r.code, 0) << r.Text();
  const fs::path alone = FreshDir("concurrent_alone");
  ASSERT_EQ(Deltabench(LoopBatchArgs("2"), alone, env).code, 0);
  ExpectSameFiles(ReadTree(dir / "out"), ReadTree(alone / "out"), "the first batch");
}

// A command refuses a directory holding another command's outputs (exit 2, nothing
// changed), and the batch there still resumes.
TEST(FaultsTest, OutputDirectoryOfAnotherKindIsRefused) {
  const fs::path dir = FreshDir("kinds");
  ASSERT_EQ(Deltabench(BatchArgs(), dir).code, 0);
  const Files batch = ReadTree(dir / "out");
  const Result run = Deltabench(RunArgs(), dir);
  EXPECT_EQ(run.code, 2) << run.Text();
  EXPECT_NE(run.err.find("out holds the outputs of a batch; deltabench run writes those of a run"),
            std::string::npos)
      << run.err;
  const Result sweep = Deltabench({"sweep", Config("hover_arm_payload.ini"), "--sweep",
                                   "controller=px4,ndob", "--episodes", "1", "--out", "out"},
                                  dir);
  EXPECT_EQ(sweep.code, 2) << sweep.Text();
  EXPECT_NE(sweep.err.find("holds the outputs of a batch"), std::string::npos) << sweep.err;
  EXPECT_TRUE(ReadTree(dir / "out") == batch) << "a refused command changed the batch";
  EXPECT_EQ(Deltabench(With(BatchArgs(), {"--resume"}), dir).code, 0);

  const fs::path run_dir = FreshDir("kinds_run");
  ASSERT_EQ(Deltabench(RunArgs(), run_dir).code, 0);
  const Result b = Deltabench(BatchArgs(), run_dir);
  EXPECT_EQ(b.code, 2) << b.Text();
  EXPECT_NE(b.err.find("holds the outputs of a run"), std::string::npos) << b.err;
}

// The batch's identity covers the plug-in's bytes: the same path holding another library
// is another batch, refused by --resume instead of mixing two controllers' rows.
TEST(FaultsTest, ReplacedPluginIsAnotherBatch) {
  const fs::path dir = FreshDir("replaced_plugin");
  const fs::path plugin = dir / "controller.so";
  fs::copy_file(DELTABENCH_EXAMPLE_PLUGIN, plugin);
  const std::vector<std::string> args = {"batch",
                                         Config("hover_arm_payload.ini"),
                                         "--controller-plugin",
                                         plugin.string(),
                                         "--episodes",
                                         "2",
                                         "--set",
                                         "episode.duration=1",
                                         "--quiet",
                                         "--out",
                                         "out"};
  ASSERT_EQ(Deltabench(args, dir).code, 0);
  const std::string manifest = Slurp(dir / "out" / "manifest.json");
  EXPECT_NE(manifest.find("\"contents\": \"fnv1a64:"), std::string::npos) << manifest;
  fs::copy_file(DELTABENCH_BROKEN_NAN, plugin, fs::copy_options::overwrite_existing);
  const Result r = Deltabench(With(args, {"--resume"}), dir);
  EXPECT_EQ(r.code, 2) << r.Text();
  EXPECT_NE(r.err.find("holds a different batch"), std::string::npos) << r.err;
}

// ------------------------------------------------------------------ inputs

// Bad bytes in any text a user gives (--set, a config's value, a [plugin] key, an event, an
// event script, a path) are input errors where they come in: exit 2 naming where, the key and
// the bytes (escaped), and what was expected, with nothing written. Before, the manifest's
// JSON writer failed on them half-way: exit 1 and a partial set of files.
TEST(FaultsTest, TextThatIsNotUtf8IsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = FreshDir("utf8");
  std::ofstream(dir / "latin1.ini")
      << "include = " << Config("hover_arm_payload.ini") << "\n[episode]\nname = caf\xe9\n";
  std::ofstream(dir / "plugin.ini")
      << "include = " << Config("hover_arm_payload.ini") << "\n[plugin]\ngain = \xff\n";
  std::ofstream(dir / "latin1.events") << "# a script\n0.5 controller.switch caf\xe9\n";
  const std::string name = "episode.name=caf\xe9";
  for (const auto& [args, where] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"run", Config("hover_arm_payload.ini"), "--set", name, "--out", "out"},
            "--set episode.name=caf\\xe9: key 'episode.name' value 'caf\\xe9': expected UTF-8 "
            "text"},
           {{"batch", Config("hover_arm_payload.ini"), "--episodes", "1", "--set", name, "--out",
             "out"},
            "key 'episode.name' value 'caf\\xe9': expected UTF-8 text"},
           {{"run", "latin1.ini", "--out", "out"},
            "latin1.ini:3: key 'episode.name' value 'caf\\xe9': expected UTF-8 text"},
           {{"batch", "latin1.ini", "--episodes", "1", "--out", "out"}, "latin1.ini:3: key"},
           {{"run", "plugin.ini", "--out", "out"},
            "plugin.ini:3: key 'plugin.gain' value '\\xff': expected UTF-8 text"},
           {{"run", Config("hover_arm_payload.ini"), "--script", "latin1.events", "--out", "out"},
            "latin1.events:2 [events] script 2: event '0.5 controller.switch caf\\xe9': "
            "expected UTF-8 text"},
           {{"run", Config("hover_arm_payload.ini"), "--event", "0.5 controller.switch caf\xe9",
             "--out", "out"},
            "--event '0.5 controller.switch caf\\xe9': expected UTF-8 text"},
           {{"run", Config("hover_arm_payload.ini"), "--out", "caf\xe9"},
            "--out 'caf\\xe9': expected UTF-8 text"}}) {
    const Result r = Deltabench(args, dir);
    const std::string what = args[0] + " " + args[1] + " ...";
    EXPECT_EQ(r.code, 2) << what << "\n" << r.Text();
    EXPECT_NE(r.err.find(where), std::string::npos) << what << "\n" << r.err;
    EXPECT_NE(r.err.find("the byte \\x"), std::string::npos) << what << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << what << ": wrote out/";
    EXPECT_FALSE(fs::exists(dir / "caf\xe9")) << what << ": wrote its --out";
  }
}

// A FIFO, a device or a directory as a config, an include, an event script or a
// randomisation file is refused before it is read (exit 2, "'PATH' is not a regular file"):
// a FIFO blocked the command forever and `--script /dev/zero` read without end. A regular
// input file larger than kMaxInputFileBytes (16 MiB) is refused too.
TEST(FaultsTest, InputFilesThatAreNotRegularFilesAreRefusedBeforeTheyAreRead) {
  const fs::path dir = FreshDir("not_regular");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  fs::create_directory(dir / "a_dir");
  std::ofstream(dir / "includes_fifo.ini") << "include = fifo\n";
  std::ofstream(dir / "big.events") << std::string((16u << 20) + 1, '#');
  const std::string hover = Config("hover_arm_payload.ini");
  for (const auto& [args, where] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"run", "fifo", "--out", "out"}, "'fifo' is not a regular file (a FIFO)"},
           {{"batch", "fifo", "--episodes", "1", "--out", "out"}, "'fifo' is not a regular file"},
           {{"run", "/dev/zero", "--out", "out"},
            "'/dev/zero' is not a regular file (a character device)"},
           {{"run", "includes_fifo.ini", "--out", "out"},
            "includes_fifo.ini:1: include 'fifo' is not a regular file (a FIFO)"},
           {{"run", hover, "--script", "fifo", "--out", "out"},
            "--script 'fifo': cannot be read ('fifo' is not a regular file (a FIFO))"},
           {{"run", hover, "--script", "/dev/zero", "--out", "out"},
            "'/dev/zero' is not a regular file (a character device)"},
           {{"run", hover, "--script", "a_dir", "--out", "out"},
            "'a_dir' is not a regular file (a directory)"},
           {{"run", hover, "--script", "big.events", "--out", "out"},
            "'big.events' is larger than 16777216 bytes"},
           {{"keys", "fifo"}, "'fifo' is not a regular file (a FIFO)"}}) {
    std::string what;
    for (const std::string& a : args) what += a + " ";
    const Result r = Deltabench(args, dir, {}, 30.0);
    EXPECT_EQ(r.code, 2) << what << "\n" << r.Text();
    EXPECT_NE(r.err.find(where), std::string::npos) << what << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << what << ": wrote out/";
  }
}

// A number option that is not finite ("nan", "inf": Boost reads them as numbers) is bad
// input in every command: `falsify --threshold nan` was taken and compared with nothing.
TEST(FaultsTest, NumberOptionsThatAreNotFiniteAreRefused) {
  const fs::path dir = FreshDir("non_finite");
  const std::string hover = Config("hover_arm_payload.ini");
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"falsify", hover, "--search", "gust.amplitude=0:3", "--threshold", "nan", "--out",
            "out"},
           {"falsify", hover, "--search", "gust.amplitude=0:3", "--threshold", "inf", "--out",
            "out"},
           {"falsify", hover, "--search", "gust.amplitude=0:3", "--threshold", "-inf", "--out",
            "out"},
           {"falsify", hover, "--search", "gust.amplitude=0:3", "--explore", "nan", "--out", "out"},
           {"envelope", hover, "--x", "payload.mass=0:0.4", "--y", "wind.speed=0:4", "--p-low",
            "nan", "--out", "out"},
           {"batch", hover, "--episodes", "1", "--episode-timeout", "inf", "--out", "out"},
           {"run", hover, "--duration", "nan", "--out", "out"},
           {"run", hover, "--episode-timeout", "nan", "--out", "out"},
           {"kin", "--workspace", "--reserve", "nan"},
           {"sim", hover, "--duration", "inf"},
           {"wind", hover, "--duration", "nan", "--out", "out/w.csv"},
           {"snapshot", hover, "--at", "1", "--fps", "inf", "--out", "out"}}) {
    std::string what;
    for (const std::string& a : args) what += a + " ";
    const Result r = Deltabench(args, dir);
    EXPECT_EQ(r.code, 2) << what << "\n" << r.Text();
    EXPECT_NE(r.err.find("': expected a finite number"), std::string::npos) << what << "\n"
                                                                            << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << what << ": wrote out/";
  }
}

// The parent of a batch fails on a full disk (its episodes.csv) while its workers have
// telemetry open (one killed by the watchdog, one still flying): exit 1 naming the file, and
// no telemetry temporary is left behind (the pool ends its workers before the batch cleans
// up); --resume then finishes the batch.
TEST(FaultsTest, WorkerTelemetryTemporaryIsRemovedWhenTheParentFailsOnAFullDisk) {
  const fs::path dir = FreshDir("telemetry_partial");
  std::vector<std::string> args = LoopBatchArgs("2");
  args[std::find(args.begin(), args.end(), "--jobs") - args.begin() + 1] = "2";
  args = With(args, {"--telemetry", "all", "--episode-timeout", "1"});
  const std::string log = (dir / "calls.log").string();
  const Result r =
      Deltabench(args, dir, Fault("write", "*/out/episodes.csv", 1, "ENOSPC", log), 60.0);
  EXPECT_EQ(r.code, 1) << r.Text();
  EXPECT_NE(r.err.find("episodes.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::is_directory(dir / "out" / "telemetry")) << Slurp(log);
  for (const auto& e : fs::recursive_directory_iterator(dir / "out")) {
    EXPECT_FALSE(IsTemporary(e.path().string())) << e.path() << " left behind";
  }
  const Result resumed = Deltabench(With(args, {"--resume"}), dir, {}, 60.0);
  EXPECT_EQ(resumed.code, 0) << resumed.Text();
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
}

// The words between the backquotes of `line`, as a shell splits them (single quotes).
std::vector<std::string> QuotedCommand(const std::string& line) {
  const std::size_t open = line.find('`');
  const std::size_t close = line.find('`', open + 1);
  if (open == std::string::npos || close == std::string::npos) return {};
  const std::string text = line.substr(open + 1, close - open - 1);
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == ' ') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else if (c == '\'') {
      const std::size_t end = text.find('\'', i + 1);
      word += text.substr(i + 1, end - i - 1);
      i = end;
      in_word = true;
    } else if (c == '\\') {
      word += text[++i];
      in_word = true;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (in_word) words.push_back(word);
  return words;
}

// SIGINT (Ctrl-C: the whole process group) or SIGTERM (the command alone) ends each command
// as before (killed by the signal, 130 or 143 in a shell), after one line on stderr naming
// the directory and the command that finishes it; that command, run as printed, finishes
// the job. Every command flies a controller held mid-episode, so the signal comes while
// episodes fly.
TEST(FaultsTest, InterruptedCommandsSayWhereTheyStoppedAndHowToFinish) {
  const std::string hover = Config("hover_arm_payload.ini");
  const std::vector<std::string> common = {"--controller-plugin",
                                           DELTABENCH_BROKEN_LOOP,
                                           "--set",
                                           "episode.duration=1",
                                           "--set",
                                           "episode.settle_time=0.5",
                                           "--out",
                                           "out"};
  struct Case {
    std::vector<std::string> args;
    std::string child;  // the process that shows the command is flying
    int signal;
  };
  const std::vector<Case> cases = {
      {{"batch", hover, "--episodes", "2", "--jobs", "1", "--quiet"}, "db-worker", SIGINT},
      {{"sweep", hover, "--sweep", "payload.mass=0.1,0.2", "--episodes", "1", "--jobs", "1",
        "--quiet"},
       "db-worker",
       SIGTERM},
      {{"sensitivity", hover, "--factor", "payload.mass=uniform(0.1, 0.3)", "--factor",
        "wind.speed=uniform(0, 2)", "--samples", "2", "--jobs", "1"},
       "db-worker",
       SIGINT},
      {{"envelope", hover, "--x", "payload.mass=0:0.4", "--y", "wind.speed=0:4", "--grid", "2",
        "--levels", "0", "--episodes", "1", "--extra-episodes", "0", "--jobs", "1"},
       "db-worker",
       SIGTERM},
      {{"falsify", hover, "--search", "payload.mass=0.1:0.3", "--budget", "4", "--jobs", "1"},
       "db-worker",
       SIGINT},
      {{"run", hover}, "db-episode", SIGTERM},
  };
  for (const Case& c : cases) {
    const std::string command = c.args[0];
    const fs::path dir = FreshDir("interrupted_" + command);
    const fs::path hold = dir / "hold";
    std::ofstream(hold) << "held\n";
    const std::vector<std::string> env = {"DELTABENCH_TEST_HOLD=" + hold.string()};
    const std::vector<std::string> args = With(c.args, common);
    Command running(args, dir, env);
    ASSERT_GT(WaitForChild(running.pid(), c.child), 0) << command;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // mid-episode, held
    ::kill(c.signal == SIGINT ? -running.pid() : running.pid(), c.signal);
    const Result r = running.Wait(60.0);
    fs::remove(hold);
    EXPECT_EQ(r.signal, c.signal) << command << "\n" << r.Text();
    const std::string head = "deltabench " + command + ": interrupted by " +
                             (c.signal == SIGINT ? "SIGINT" : "SIGTERM") + "; ";
    std::vector<std::string> said;  // the lines that say so: one, from the command alone
    std::istringstream lines(r.err);
    for (std::string l; std::getline(lines, l);) {
      if (l.find("interrupted by") != std::string::npos) said.push_back(l);
    }
    ASSERT_EQ(said.size(), 1u) << command << "\n" << r.err;
    EXPECT_EQ(said[0].rfind(head, 0), 0u) << command << "\n" << r.err;
    if (command == "run") {
      EXPECT_NE(said[0].find("no file in out is half-written"), std::string::npos) << r.err;
      continue;
    }
    std::vector<std::string> again = QuotedCommand(said[0]);
    ASSERT_GE(again.size(), 3u) << r.err;
    EXPECT_EQ(again.front(), "deltabench");
    EXPECT_EQ(again.back(), "--resume");
    EXPECT_EQ(std::vector<std::string>(again.begin() + 1, again.end() - 1), args) << r.err;
    const Result finished =
        Deltabench(std::vector<std::string>(again.begin() + 1, again.end()), dir, env, 120.0);
    EXPECT_EQ(finished.code, 0) << command << ", then " << r.err << finished.Text();
  }
}

// ------------------------------------------------------------------ re-runs and identities

std::vector<std::string> SweepArgs(const std::string& values) {
  return {"sweep",      Config("hover_arm_payload.ini"),
          "--sweep",    "payload.mass=" + values,
          "--episodes", "2",
          "--jobs",     "1",
          "--metrics",  "base_rmse",
          "--set",      "episode.duration=0.5",
          "--set",      "episode.settle_time=0.25",
          "--quiet",    "--out",
          "out"};
}

// A sweep's identity holds its axes and their values: a sweep over a directory holding a
// sweep of other values is refused (exit 2, naming the directory and what differs) and
// changes nothing, instead of replacing the tables and mixing the two sweeps' cells.
TEST(FaultsTest, SweepOverASweepOfOtherValuesIsRefused) {
  const fs::path dir = FreshDir("sweep_other_values");
  ASSERT_EQ(Deltabench(SweepArgs("0.1,0.2"), dir).code, 0);
  const Files before = ReadTree(dir / "out");
  const Result r = Deltabench(SweepArgs("0.1,0.3"), dir);
  EXPECT_EQ(r.code, 2) << r.Text();
  EXPECT_NE(r.err.find("--out out holds another sweep (axes payload.mass=0.1,0.2 there, "
                       "payload.mass=0.1,0.3 here)"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(ReadTree(dir / "out") == before) << "a refused sweep changed the directory";
  // the same sweep again resumes every cell
  const Result again = Deltabench(With(SweepArgs("0.1,0.2"), {"--resume"}), dir);
  EXPECT_EQ(again.code, 0) << again.Text();
  ExpectSameFiles(ReadTree(dir / "out"), before, "the sweep resumed");
}

// --telemetry is part of a batch's identity: --resume with another policy is refused
// instead of mixing the two in telemetry/.
TEST(FaultsTest, ResumeWithAnotherTelemetryIsRefused) {
  const fs::path dir = FreshDir("resume_telemetry");
  std::vector<std::string> args = BatchArgs();
  args[std::find(args.begin(), args.end(), "all") - args.begin()] = "none";
  ASSERT_EQ(Deltabench(args, dir).code, 0);
  const Files before = ReadTree(dir / "out");
  const Result r = Deltabench(With(BatchArgs(), {"--resume"}), dir);  // --telemetry all
  EXPECT_EQ(r.code, 2) << r.Text();
  EXPECT_NE(r.err.find("holds a different batch"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--telemetry"), std::string::npos) << r.err;
  EXPECT_TRUE(ReadTree(dir / "out") == before) << "a refused resume changed the batch";
}

// The manifest of a resumed batch is the uninterrupted one's, byte for byte (the command
// line aside): it records nothing of the invocation, such as how many workers flew it.
TEST(FaultsTest, ResumedBatchHasTheManifestOfAnUninterruptedOne) {
  const fs::path dir = FreshDir("resumed_manifest");
  std::vector<std::string> args = BatchArgs();
  args[std::find(args.begin(), args.end(), "--jobs") - args.begin() + 1] = "2";
  ASSERT_EQ(Deltabench(args, dir).code, 0);
  const std::string manifest = Slurp(dir / "out" / "manifest.json");
  const Result r = Deltabench(With(args, {"--resume"}), dir);  // nothing left to fly
  EXPECT_EQ(r.code, 0) << r.Text();
  EXPECT_TRUE(ManifestCore(Slurp(dir / "out" / "manifest.json")) == ManifestCore(manifest))
      << "the resumed batch's manifest differs";
  const Result one = Deltabench(With(BatchArgs(), {"--resume"}), dir);  // --jobs 1
  EXPECT_EQ(one.code, 0) << one.Text();
  EXPECT_TRUE(ManifestCore(Slurp(dir / "out" / "manifest.json")) == ManifestCore(manifest))
      << "the manifest of the batch resumed on one worker differs";
}

std::vector<std::string> SensitivityArgs() {
  return {"sensitivity", Config("hover_arm_payload.ini"),
          "--factor",    "payload.mass=uniform(0.1,0.3)",
          "--samples",   "2",
          "--bootstrap", "100",
          "--jobs",      "1",
          "--set",       "episode.duration=0.5",
          "--set",       "episode.settle_time=0.25",
          "--out",       "out"};
}

// Every command's directory kind is its manifest's: a sensitivity analysis killed (or out
// of disk) between its plot and its table is still a sensitivity analysis, which --resume
// finishes to the bytes of one never interrupted.
TEST(FaultsTest, SensitivityKilledBetweenItsPlotAndItsTableResumes) {
  const fs::path ref_dir = FreshDir("sensitivity_whole");
  const Result whole = Deltabench(SensitivityArgs(), ref_dir);
  ASSERT_EQ(whole.code, 0) << whole.Text();
  const Files reference = ReadTree(ref_dir / "out");
  if (!reference.count("sensitivity_base_rmse.png")) GTEST_SKIP() << "no gnuplot: no plot";
  for (const std::string action : {"kill", "ENOSPC"}) {
    const fs::path dir = FreshDir("sensitivity_cut_" + action);
    const Result cut =
        Deltabench(SensitivityArgs(), dir, Fault("rename", "*/out/sensitivity.csv", 1, action));
    ASSERT_TRUE(fs::exists(dir / "out" / "sensitivity_base_rmse.png")) << action;
    ASSERT_FALSE(fs::exists(dir / "out" / "sensitivity.csv")) << action << "\n" << cut.Text();
    const Result resumed = Deltabench(With(SensitivityArgs(), {"--resume"}), dir);
    EXPECT_EQ(resumed.code, 0) << action << "\n" << resumed.Text();
    ExpectSameFiles(ReadTree(dir / "out"), reference, "sensitivity cut by " + action + ", resumed");
  }
}

// A sweep whose flights all fail has results (the failures): exit 0, its table says 100 %
// failures, its plot is drawn and says that no cell has a value, and --resume exits 0 too.
TEST(FaultsTest, SweepWhoseFlightsAllFailIsAResult) {
  const fs::path dir = FreshDir("sweep_all_fail");
  // the plug-in crashes its worker at t = 0.5 s, in every episode
  const std::vector<std::string> args = With(
      SweepArgs("0.1,0.2"),
      {"--controller-plugin", DELTABENCH_BROKEN_SEGV, "--set", "episode.duration=1"});
  const Result r = Deltabench(args, dir);
  EXPECT_EQ(r.code, 0) << r.Text();
  EXPECT_NE(Slurp(dir / "out" / "sweep.md").find("100"), std::string::npos);
  if (r.out.find("plots skipped") == std::string::npos) {
    EXPECT_GT(Slurp(dir / "out" / "base_rmse.png").size(), 1000u) << r.Text();
    EXPECT_NE(Slurp(dir / "out" / "base_rmse.gp").find("no cell has a value"), std::string::npos);
  }
  const Result resumed = Deltabench(With(args, {"--resume"}), dir);
  EXPECT_EQ(resumed.code, 0) << resumed.Text();
}

// ------------------------------------------------------------------ every command's writes

/// A command of the fault suite: its arguments (writing into `out`), the paths the faults
/// leave alone (the batches inside it, whose every write the batch's cases fail), what
/// its directory needs first, and more environment.
struct FaultJob {
  std::string name;
  std::vector<std::string> args;
  std::string exclude;
  std::function<void(const fs::path& dir)> setup;
  std::vector<std::string> env;
};

std::vector<std::string> JobEnv(const FaultJob& job, const std::string& op, long nth,
                                const std::string& action, const std::string& log = "") {
  std::vector<std::string> env = Fault(op, "*/out*", nth, action, log);
  if (!job.exclude.empty()) env.push_back("DBFAULT_EXCLUDE=" + job.exclude);
  env.insert(env.end(), job.env.begin(), job.env.end());
  return env;
}

/// Fails every write, fsync and rename of `job`'s outputs once, in turn: exit 1 with the
/// file named, nothing incomplete under a final name. Returns the number of cases (0 when
/// the job cannot run here, `skip` then says why).
int EveryFailedWrite(const FaultJob& job, std::string* skip) {
  const fs::path ref_dir = FreshDir("reference_" + job.name);
  if (job.setup) job.setup(ref_dir);
  const Result whole = Deltabench(job.args, ref_dir, job.env);
  if (whole.err.find("rendering unavailable") != std::string::npos ||
      whole.err.find("ffmpeg is not installed") != std::string::npos) {
    *skip = whole.err;
    return 0;
  }
  EXPECT_EQ(whole.code, 0) << job.name << "\n" << whole.Text();
  const Files reference = ReadTree(ref_dir / "out");
  int cases = 0;
  for (const auto& [op, action] : std::vector<std::array<std::string, 2>>{
           {"write", "ENOSPC"}, {"fsync", "EIO"}, {"rename", "EDQUOT"}}) {
    const fs::path calls_dir = FreshDir(job.name + "_calls_" + op);
    if (job.setup) job.setup(calls_dir);
    const std::string log = (calls_dir / "calls.log").string();
    EXPECT_EQ(Deltabench(job.args, calls_dir, JobEnv(job, op, 0, action, log)).code, 0);
    std::vector<std::string> calls;
    std::istringstream in(Slurp(log));
    for (std::string line; std::getline(in, line);) calls.push_back(line);
    EXPECT_GE(calls.size(), 2u) << job.name << " " << op;
    for (std::size_t n = 1; n <= calls.size(); ++n) {
      const std::string what =
          job.name + ", " + op + " #" + std::to_string(n) + " (" + calls[n - 1] + ")";
      const fs::path dir = FreshDir(job.name + "_" + op + std::to_string(n));
      if (job.setup) job.setup(dir);
      const Result r = Deltabench(job.args, dir, JobEnv(job, op, static_cast<long>(n), action));
      EXPECT_EQ(r.code, 1) << what << "\n" << r.Text();
      EXPECT_NE(r.err.find("cannot write '"), std::string::npos) << what << "\n" << r.err;
      if (!FinalName(calls[n - 1]).empty()) {
        EXPECT_NE(r.err.find(FinalName(calls[n - 1]) + "'"), std::string::npos) << what << "\n"
                                                                                << r.err;
      }
      ExpectNothingHalfWritten(ReadTree(dir / "out"), reference, what);
      ++cases;
    }
  }
  return cases;
}

void ExpectEveryFailedWrite(const FaultJob& job) {
  std::string skip;
  const int cases = EveryFailedWrite(job, &skip);
  if (cases == 0 && !skip.empty()) GTEST_SKIP() << skip;
  std::printf("%d failing writes, fsyncs and renames of %s\n", cases, job.name.c_str());
}

TEST(FaultsTest, SweepReportsEveryFailedWrite) {
  ExpectEveryFailedWrite({"sweep", SweepArgs("0.1"), "*/cells/*", {}, {}});
}

TEST(FaultsTest, MergeReportsEveryFailedWrite) {
  // two shards of a batch, made once, merged into out
  static const fs::path shards = [] {
    const fs::path d = FreshDir("merge_shards");
    for (const std::string k : {"1", "2"}) {
      std::vector<std::string> args = BatchArgs();
      args.back() = "s" + k;
      args = With(args, {"--shard", k + "/2"});
      EXPECT_EQ(Deltabench(args, d).code, 0);
    }
    return d;
  }();
  ExpectEveryFailedWrite(
      {"merge",
       {"merge", (shards / "s1").string(), (shards / "s2").string(), "--out", "out"},
       "",
       {},
       {}});
}

TEST(FaultsTest, ReproduceReportsEveryFailedWrite) {
  ExpectEveryFailedWrite(
      {"reproduce",
       {"reproduce", "--only", "2", "--episodes", "1", "--jobs", "2", "--set",
        "episode.duration=0.5", "--set", "episode.settle_time=0.25", "--quiet", "--out", "out"},
       "*/cells/*",
       {},
       {"DELTABENCH_DATA_DIR=" + fs::absolute(".").string()}});
}

TEST(FaultsTest, SensitivityReportsEveryFailedWrite) {
  ExpectEveryFailedWrite({"sensitivity", SensitivityArgs(), "*/design/*", {}, {}});
}

TEST(FaultsTest, EnvelopeReportsEveryFailedWrite) {
  ExpectEveryFailedWrite({"envelope",
                          {"envelope",
                           Config("hover_arm_payload.ini"),
                           "--x",
                           "payload.mass=0.05:0.4",
                           "--y",
                           "gust.amplitude=0:8",
                           "--fix",
                           "gust.time=0.2",
                           "--fail-if",
                           "base_max_error>0.05",
                           "--grid",
                           "2",
                           "--levels",
                           "1",
                           "--episodes",
                           "1",
                           "--extra-episodes",
                           "0",
                           "--jobs",
                           "2",
                           "--set",
                           "episode.duration=0.5",
                           "--set",
                           "episode.settle_time=0.25",
                           "--out",
                           "out"},
                          "*/rounds/*",
                          {},
                          {}});
}

TEST(FaultsTest, FalsifyReportsEveryFailedWrite) {
  ExpectEveryFailedWrite(
      {"falsify",
       {"falsify", Config("hover_arm_payload.ini"), "--search", "gust.amplitude=0:4", "--fix",
        "gust.time=0.2", "--budget", "3", "--starts", "1", "--jobs", "2", "--set",
        "episode.duration=0.5", "--set", "episode.settle_time=0.25", "--out", "out"},
       "*/rounds/*",
       {},
       {}});
}

TEST(FaultsTest, SnapshotVideoReportsEveryFailedWrite) {
  ExpectEveryFailedWrite(
      {"snapshot_video",
       {"snapshot", Config("hover_arm_payload.ini"), "--snapshot-every", "0.25", "--set",
        "episode.duration=0.5", "--size", "64x48", "--video", "out/flight.mp4", "--out", "out"},
       "",
       {},
       {}});
}

}  // namespace
