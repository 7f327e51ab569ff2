#include "bench/io/output_dir.h"

#include "common/enum_names.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <system_error>

#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

bool IsDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// whether DIR/manifest.json has the top-level key `key` (manifests are written with
// nlohmann's dump(2): a top-level key is a line starting with two spaces and its quoted
// name); false when there is no readable manifest
bool ManifestHasKey(const fs::path& dir, const std::string& key) {
  std::string text;
  try {
    text = ReadFileText((dir / "manifest.json").string());
  } catch (const std::exception&) {
    return false;
  }
  return text.find("\n  \"" + key + "\": ") != std::string::npos;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// what the other process wrote into its lock: "PID COMMAND"
std::string Holder(int fd) {
  char buf[256] = {0};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string text = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const auto space = text.find(' ');
  if (text.empty()) return "another process";
  if (space == std::string::npos) return "pid " + text;
  return "pid " + text.substr(0, space) + " (" + text.substr(space + 1) + ")";
}

}  // namespace

constexpr EnumNames<OutputKind, 9> kOutputKinds{{
    {OutputKind::kNone, "nothing"},
    {OutputKind::kRun, "a run"},
    {OutputKind::kBatch, "a batch"},
    {OutputKind::kSweep, "a sweep"},
    {OutputKind::kReproduce, "a reproduction"},
    {OutputKind::kSnapshot, "snapshots"},
    {OutputKind::kSensitivity, "a sensitivity analysis"},
    {OutputKind::kEnvelope, "a failure envelope"},
    {OutputKind::kFalsify, "a falsification"}}};

std::string OutputKindName(OutputKind kind) { return NameOf(kOutputKinds, kind); }

OutputKind DetectOutputKind(const std::string& dir_text) {
  const fs::path dir(dir_text);
  if (!IsDirectory(dir)) return OutputKind::kNone;
  if (Exists(dir / "reproduce.md")) return OutputKind::kReproduce;
  bool experiment_cells = false;
  bool pictures = false;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("exp", 0) == 0 && IsDirectory(entry.path() / "cells")) experiment_cells = true;
    if (EndsWith(name, ".png") || EndsWith(name, ".mp4")) pictures = true;
  }
  if (experiment_cells) return OutputKind::kReproduce;
  // the analyses: their own tables, or the key their manifest names them by
  if (Exists(dir / "sensitivity.csv") || ManifestHasKey(dir, "sensitivity")) {
    return OutputKind::kSensitivity;
  }
  if (Exists(dir / "envelope.csv") || ManifestHasKey(dir, "envelope")) return OutputKind::kEnvelope;
  if (Exists(dir / "history.csv") || ManifestHasKey(dir, "falsify")) return OutputKind::kFalsify;
  if (Exists(dir / "sweep.csv") || Exists(dir / "sweep.md") || IsDirectory(dir / "cells") ||
      ManifestHasKey(dir, "axes")) {
    return OutputKind::kSweep;
  }
  if (Exists(dir / "episodes.csv") || ManifestHasKey(dir, "batch")) return OutputKind::kBatch;
  if (Exists(dir / "telemetry.csv") || Exists(dir / "summary.json") ||
      Exists(dir / "manifest.json")) {
    return OutputKind::kRun;
  }
  return pictures ? OutputKind::kSnapshot : OutputKind::kNone;
}

OutputDirLock::OutputDirLock(const std::string& dir, const std::string& command) : dir_(dir) {
  const std::string path = (fs::path(dir) / ".lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    throw InputError("--out " + dir + ": cannot create its lock " + path + " (" +
                     std::strerror(errno) + ")");
  }
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EINTR) continue;
    const int error = errno;
    const std::string holder = error == EWOULDBLOCK ? Holder(fd_) : std::string();
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw InputError("--out " + dir + " is in use by " + holder +
                       "; wait for it to end or choose another output directory");
    }
    throw InputError("--out " + dir + ": cannot lock " + path + " (" + std::strerror(error) + ")");
  }
  // who holds it, for the message of a second command (best effort: a full disk only
  // costs that message its pid)
  const std::string text = std::to_string(::getpid()) + " deltabench " + command + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t ignored = ::pwrite(fd_, text.data(), text.size(), 0);
    (void)ignored;
  }
}

std::shared_ptr<const OutputDirLock> LockOutputDir(const std::string& dir, OutputKind kind,
                                                   const std::string& command) {
  PrepareOutputDir(dir);
  // the directories this process holds, by canonical path (one command per process; a
  // command that locks its directory and then runs a batch in it holds one lock)
  static std::map<std::string, std::weak_ptr<const OutputDirLock>> held;
  std::error_code ec;
  const std::string key = fs::weakly_canonical(fs::path(dir), ec).string();
  std::shared_ptr<const OutputDirLock> lock = held[key].lock();
  const bool fresh = lock == nullptr;
  if (fresh) lock = std::make_shared<const OutputDirLock>(dir, command);
  const OutputKind found = DetectOutputKind(dir);
  if (kind != OutputKind::kNone && found != OutputKind::kNone && found != kind) {
    throw InputError("--out " + dir + " holds the outputs of " + OutputKindName(found) +
                     "; deltabench " + command + " writes those of " + OutputKindName(kind) +
                     " and would overwrite or mix with them: choose another output directory");
  }
  if (fresh) {
    RemoveTemporaries(dir);
    held[key] = lock;
  }
  return lock;
}

OutputDirLock::~OutputDirLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace deltabench::bench
