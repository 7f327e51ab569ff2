#include "bench/io/output_dir.h"

#include "common/enum_names.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <system_error>
#include <utility>
#include <vector>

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

// whether the manifest `text` has the top-level key `key` (manifests are written with
// nlohmann's dump(2): a top-level key is a line starting with two spaces and its quoted
// name)
bool ManifestHasKey(const std::string& text, const std::string& key) {
  return text.find("\n  \"" + key + "\": ") != std::string::npos;
}

// the string value of the top-level key `key` of DIR/manifest.json ("" when there is none)
std::string ManifestString(const std::string& text, const std::string& key) {
  const std::string head = "\n  \"" + key + "\": \"";
  const auto at = text.find(head);
  if (at == std::string::npos) return "";
  const auto begin = at + head.size();
  const auto end = text.find('"', begin);
  return end == std::string::npos ? "" : text.substr(begin, end - begin);
}

// a JSON string literal of `s` (the command line's words; control characters escaped)
std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// `dir` as the directory it names (symbolic links resolved), without a trailing slash, "."
// and "..": what its staging directory is named beside
std::string PlainPath(const std::string& dir) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(fs::path(dir), ec), ec).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();
  return p.string();
}

// the staging directory of `run` inside DIR, where there is no room beside it
constexpr const char* kInnerStaging = ".next.partial";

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

constexpr EnumNames<OutputKind, 9> kOutputKindKeys{{{OutputKind::kNone, ""},
                                                    {OutputKind::kRun, "run"},
                                                    {OutputKind::kBatch, "batch"},
                                                    {OutputKind::kSweep, "sweep"},
                                                    {OutputKind::kReproduce, "reproduce"},
                                                    {OutputKind::kSnapshot, "snapshot"},
                                                    {OutputKind::kSensitivity, "sensitivity"},
                                                    {OutputKind::kEnvelope, "envelope"},
                                                    {OutputKind::kFalsify, "falsify"}}};

std::string OutputKindName(OutputKind kind) { return NameOf(kOutputKinds, kind); }

std::string OutputKindKey(OutputKind kind) { return NameOf(kOutputKindKeys, kind); }

OutputKind DetectOutputKind(const std::string& dir_text) {
  const fs::path dir(dir_text);
  if (!IsDirectory(dir)) return OutputKind::kNone;
  // the manifest's word, when it has one
  std::string manifest;
  try {
    manifest = ReadFileText((dir / "manifest.json").string());
  } catch (const std::exception&) {
    manifest.clear();
  }
  if (const std::string key = ManifestString(manifest, "kind"); !key.empty()) {
    if (const auto kind = FindName(kOutputKindKeys, key); kind) return *kind;
  }
  // an earlier version's directory: its manifest's keys, else its files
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
  if (Exists(dir / "sensitivity.csv") || ManifestHasKey(manifest, "sensitivity")) {
    return OutputKind::kSensitivity;
  }
  if (Exists(dir / "envelope.csv") || ManifestHasKey(manifest, "envelope"))
    return OutputKind::kEnvelope;
  if (Exists(dir / "history.csv") || ManifestHasKey(manifest, "falsify"))
    return OutputKind::kFalsify;
  if (Exists(dir / "sweep.csv") || Exists(dir / "sweep.md") || IsDirectory(dir / "cells") ||
      ManifestHasKey(manifest, "axes")) {
    return OutputKind::kSweep;
  }
  if (Exists(dir / "episodes.csv") || ManifestHasKey(manifest, "batch")) return OutputKind::kBatch;
  if (!manifest.empty() || Exists(dir / "telemetry.csv") || Exists(dir / "summary.json") ||
      Exists(dir / "manifest.json")) {
    return OutputKind::kRun;
  }
  return pictures ? OutputKind::kSnapshot : OutputKind::kNone;
}

namespace {

std::string KindManifest(OutputKind kind, const std::vector<std::string>& command_line,
                         bool complete) {
  std::string words;
  for (const std::string& w : command_line) words += (words.empty() ? "" : ", ") + JsonString(w);
  return "{\n  \"kind\": \"" + OutputKindKey(kind) +
         "\",\n  \"complete\": " + (complete ? "true" : "false") + ",\n  \"command_line\": [" +
         words + "]\n}\n";
}

}  // namespace

void WriteStartManifest(const std::string& dir, OutputKind kind,
                        const std::vector<std::string>& command_line) {
  const std::string path = (fs::path(dir) / "manifest.json").string();
  if (Exists(path)) return;
  WriteFileAtomic(path, KindManifest(kind, command_line, false));
}

void WriteKindManifest(const std::string& dir, OutputKind kind,
                       const std::vector<std::string>& command_line) {
  WriteFileAtomic((fs::path(dir) / "manifest.json").string(),
                  KindManifest(kind, command_line, true));
}

OutputDirLock::OutputDirLock(const std::string& dir, const std::string& command) : dir_(dir) {
  const std::string path = (fs::path(dir) / ".lock").string();
  while (true) {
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
      throw InputError("--out " + dir + ": cannot lock " + path + " (" + std::strerror(error) +
                       ")");
    }
    // the lock is the file DIR/.lock names now: `run` swaps its directory whole (the new
    // one's lock held as well), so a lock taken on the file of the directory swapped out
    // is taken again on the one in its place
    struct stat held {};
    struct stat named {};
    if (::fstat(fd_, &held) == 0 && ::stat(path.c_str(), &named) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      break;
    }
    ::close(fd_);
    fd_ = -1;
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
    // the staging directory of a `run` killed before it swapped it in (StagedOutputDir)
    for (const std::string& staging :
         {PlainPath(dir) + kTemporarySuffix, PlainPath(dir) + "/" + kInnerStaging}) {
      if (IsDirectory(staging)) fs::remove_all(staging, ec);
    }
    held[key] = lock;
  }
  return lock;
}

OutputDirLock::~OutputDirLock() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

int SyncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno;
  int error = 0;
  if (::fsync(fd) != 0 && errno != EINVAL) error = errno;
  ::close(fd);
  return error;
}

}  // namespace

StagedOutputDir::StagedOutputDir(std::shared_ptr<const OutputDirLock> dir_lock,
                                 const std::string& command)
    : dir_lock_(std::move(dir_lock)),
      dir_(dir_lock_->dir()),
      staging_(PlainPath(dir_) + kTemporarySuffix) {
  std::error_code ec;
  fs::remove_all(staging_, ec);
  try {
    PrepareOutputDir(staging_);
  } catch (const InputError&) {
    // no room beside DIR (a parent the user cannot write): inside it, renamed in one by one
    staging_ = PlainPath(dir_) + "/" + kInnerStaging;
    inside_ = true;
    fs::remove_all(staging_, ec);
    PrepareOutputDir(staging_);
  }
  lock_ = std::make_unique<OutputDirLock>(staging_, command);
}

StagedOutputDir::~StagedOutputDir() {
  if (replaced_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedOutputDir::Replace(const std::function<bool(const std::string& name)>& own) {
  const std::string target = PlainPath(dir_);
  bool whole = true;  // DIR holds the command's files alone
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(target, ec)) {
    const std::string name = entry.path().filename().string();
    std::error_code ignored;
    if (name == ".lock" || (own(name) && entry.is_regular_file(ignored))) continue;
    whole = false;
  }
  if (inside_) whole = false;
  // a directory a process works in is not swapped out from under it (this one's, at least)
  const std::string cwd = PlainPath(".");
  if (cwd == target || cwd.rfind(target + "/", 0) == 0) whole = false;
  if (whole) {
    struct stat old {};
    if (::stat(target.c_str(), &old) == 0) (void)::chmod(staging_.c_str(), old.st_mode & 07777);
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
      replaced_ = true;
      // DIR's lock is now the file the staging directory's lock holds: the directory's
      // holder holds it from here on (and the old one goes with the old set)
      std::swap(dir_lock_->fd_, lock_->fd_);
      std::error_code ignored;
      fs::remove_all(staging_, ignored);  // the old set
      if (const int error = SyncDirectory(fs::path(target).parent_path().string()); error != 0) {
        throw OutputError(OutputErrorText(dir_, "fsync of its parent directory", error));
      }
      return;
    }
    const int error = errno;
    if (error != EINVAL && error != ENOSYS && error != EXDEV && error != ENOTSUP &&
        error != EBUSY && error != EPERM) {
      throw OutputError(OutputErrorText(dir_, "putting the new set in its place", error));
    }
  }
  ReplaceFileByFile(own);
}

void StagedOutputDir::ReplaceFileByFile(const std::function<bool(const std::string& name)>& own) {
  const std::string target = PlainPath(dir_);
  const auto fail = [&](const std::string& name, const std::string& step, int error) {
    throw OutputError(OutputErrorText((fs::path(dir_) / name).string(), step, error));
  };
  // no manifest while the set is changed: a directory with one holds a whole record
  const std::string manifest = target + "/manifest.json";
  if (::unlink(manifest.c_str()) != 0 && errno != ENOENT)
    fail("manifest.json", "removing it", errno);
  if (const int error = SyncDirectory(target); error != 0) fail("", "fsync", error);
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(staging_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name != ".lock" && name != "manifest.json") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  // the old set's files that the new one does not have go
  for (const auto& entry : fs::directory_iterator(target, ec)) {
    const std::string name = entry.path().filename().string();
    std::error_code ignored;
    if (name == ".lock" || !own(name) || !entry.is_regular_file(ignored)) continue;
    if (std::find(names.begin(), names.end(), name) == names.end())
      fs::remove(entry.path(), ignored);
  }
  if (fs::exists(staging_ + "/manifest.json")) names.push_back("manifest.json");  // last
  for (const std::string& name : names) {
    if (::rename((staging_ + "/" + name).c_str(), (target + "/" + name).c_str()) != 0) {
      fail(name, "rename", errno);
    }
    if (const int error = SyncDirectory(target); error != 0)
      fail(name, "fsync of its directory", error);
  }
  replaced_ = false;  // the staging directory (now empty but for its lock) is removed
}

}  // namespace deltabench::bench
