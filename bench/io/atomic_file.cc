#include "bench/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "bench/io/errors.h"

namespace deltabench::bench {

namespace fs = std::filesystem;

namespace {

std::string DirectoryOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// fsync of the directory holding `path`, so that a rename in it survives a power cut;
// 0 or the errno (file systems that cannot sync a directory answer EINVAL: not an error)
int SyncDirectoryOf(const std::string& path) {
  const int dir = ::open(DirectoryOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) return errno;
  int error = 0;
  if (::fsync(dir) != 0 && errno != EINVAL) error = errno;
  ::close(dir);
  return error;
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::string OutputErrorText(const std::string& path, const std::string& step, int error) {
  std::string text = "cannot write '" + path + "'";
  if (!step.empty()) text += " (" + step + ")";
  return text + ": " + std::strerror(error);
}

void PrepareOutputDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError("--out " + dir + ": cannot create the output directory (" +
                     (ec ? ec.message() : std::string("not a directory")) + ")");
  }
  if (access(dir.c_str(), W_OK) != 0) {
    throw InputError("--out " + dir + ": the output directory is not writable");
  }
}

namespace {

// "a FIFO": what a file of this mode is, for messages
std::string KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

std::string NotRegularText(const std::string& path, mode_t mode) {
  return "'" + path + "' is not a regular file (" + KindOf(mode) + ")";
}

}  // namespace

std::string NotRegularFileProblem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return "";
  return NotRegularText(path, st.st_mode);
}

std::string ReadFileText(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw std::runtime_error("cannot read '" + path + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    throw std::runtime_error("cannot read '" + path + "': " + std::strerror(error));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error(NotRegularText(path, st.st_mode));
  }
  const auto too_large = [&path, max_bytes] {
    return std::runtime_error("'" + path + "' is larger than " + std::to_string(max_bytes) +
                              " bytes, the most read from an input file");
  };
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw too_large();
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char chunk[65536];
  while (true) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw std::runtime_error("cannot read '" + path + "': " + std::strerror(error));
    }
    if (n == 0) break;
    if (static_cast<std::size_t>(n) > max_bytes - text.size()) {  // it grew while read
      ::close(fd);
      throw too_large();
    }
    text.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

// ---------------------------------------------------------------- DurableFile

DurableFile::DurableFile(std::string path)
    : path_(std::move(path)), temporary_(path_ + kTemporarySuffix) {
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int error = errno;
    throw OutputError(OutputErrorText(path_, "creating '" + temporary_ + "'", error));
  }
}

DurableFile::~DurableFile() { Discard(); }

void DurableFile::Fail(const std::string& step, int error) {
  Discard();
  throw OutputError(OutputErrorText(path_, step, error));
}

void DurableFile::Write(const char* data, std::size_t size) {
  if (fd_ < 0) throw OutputError("cannot write '" + path_ + "': already closed");
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Fail("", errno);
    if (n == 0) Fail("", EIO);
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

void DurableFile::Commit() {
  if (fd_ < 0) throw OutputError("cannot write '" + path_ + "': already closed");
  if (::fsync(fd_) != 0) Fail("fsync", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw OutputError(OutputErrorText(path_, "close", error));
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw OutputError(OutputErrorText(path_, "renaming '" + temporary_ + "' to it", error));
  }
  if (const int error = SyncDirectoryOf(path_); error != 0) {
    throw OutputError(OutputErrorText(path_, "fsync of its directory", error));
  }
}

void DurableFile::Discard() noexcept {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  ::unlink(temporary_.c_str());
}

// ---------------------------------------------------------------- whole files

void WriteFileAtomic(const std::string& path, const std::string& text) {
  DurableFile file(path);
  file.Write(text);
  file.Commit();
}

void PublishFile(const std::string& temporary, const std::string& path) {
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw OutputError(OutputErrorText(path, "opening '" + temporary + "'", error));
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    throw OutputError(OutputErrorText(path, "fsync", error));
  }
  ::close(fd);
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw OutputError(OutputErrorText(path, "renaming '" + temporary + "' to it", error));
  }
  if (const int error = SyncDirectoryOf(path); error != 0) {
    throw OutputError(OutputErrorText(path, "fsync of its directory", error));
  }
}

std::string FileContentHash(const std::string& path) {
  std::string text;
  try {
    text = ReadFileText(path);
  } catch (const std::exception& e) {
    return std::string("unreadable (") + e.what() + ")";
  }
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void CopyFileDurably(const std::string& from, const std::string& to) {
  WriteFileAtomic(to, ReadFileText(from));
}

void RemoveTemporaries(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  const std::string suffix = kTemporarySuffix;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const bool temporary = EndsWith(name, suffix) || name.find(suffix + ".") != std::string::npos;
    std::error_code ignored;
    if (temporary && entry.is_regular_file(ignored)) fs::remove(entry.path(), ignored);
  }
}

// ---------------------------------------------------------------- AppendFile

AppendFile::AppendFile(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw OutputError(OutputErrorText(path_, "opening it for appending", errno));
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::Append(const std::string& text) {
  if (fd_ < 0) throw OutputError("cannot write '" + path_ + "': already closed");
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError(OutputErrorText(path_, "", n < 0 ? errno : EIO));
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void AppendFile::Close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw OutputError(OutputErrorText(path_, "close", errno));
}

}  // namespace deltabench::bench
