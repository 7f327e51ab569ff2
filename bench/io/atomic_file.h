#pragma once

#include <cstddef>
#include <string>

/// The one way every output file of the bench reaches the disk. A file is written to a
/// temporary beside it (NAME + kTemporarySuffix, in the same directory), every write
/// checked; then the temporary is flushed to the device (fsync), closed (checked), renamed
/// to NAME and the directory is flushed (fsync), so that NAME holds either its complete
/// new bytes or what it held before, whatever fails or is killed. On a failure the
/// temporary is removed and an OutputError names the file and the system's reason
/// ("cannot write 'out/summary.json': No space left on device").
namespace deltabench::bench {

/// What the temporary of an output file NAME is called: NAME + ".partial".
inline constexpr const char* kTemporarySuffix = ".partial";

/// Creates `dir` (and parents) and checks it is writable; throws InputError naming it.
void PrepareOutputDir(const std::string& dir);

/// The most bytes the bench reads from one file a user writes by hand (a scenario file, an
/// include, an event script): 16 MiB. The shipped configs are 1 to 4
/// KiB and an event script is a line per event, so a file this large is not an input but a
/// mistake (a log, a disk image), and reading it whole would hold it all in memory.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{16} << 20;

/// The whole content of the regular file at `path`, at most `max_bytes` of it. The file is
/// opened without blocking and checked before anything is read, so that a FIFO (which would
/// wait for a writer forever), a device (`/dev/zero`: endless), a socket or a directory is
/// refused at once. Throws std::runtime_error "'PATH' is not a regular file (a FIFO)",
/// "'PATH' is larger than N bytes", or "cannot read 'PATH': REASON" (missing, unreadable).
std::string ReadFileText(const std::string& path,
                         std::size_t max_bytes = static_cast<std::size_t>(-1));

/// "'PATH' is not a regular file (a FIFO)" when `path` exists and is not a regular file
/// (a directory, FIFO, device or socket; a link is followed), else "".
std::string NotRegularFileProblem(const std::string& path);

/// An output file being written: bytes go to its temporary until Commit() gives it its
/// name. Destroyed without Commit() (an exception, a discarded result), it removes the
/// temporary and leaves NAME as it was.
class DurableFile {
 public:
  /// Creates (truncates) the temporary of `path`. Throws OutputError naming `path`.
  explicit DurableFile(std::string path);
  ~DurableFile();
  DurableFile(const DurableFile&) = delete;
  DurableFile& operator=(const DurableFile&) = delete;

  /// Appends `size` bytes (retrying short writes and EINTR). Throws OutputError naming the
  /// file after removing the temporary.
  void Write(const char* data, std::size_t size);
  void Write(const std::string& text) { Write(text.data(), text.size()); }
  /// fsync, close, rename to the final name, fsync of the directory. Throws OutputError
  /// naming the file (the temporary removed; when only the directory's fsync failed the
  /// file is complete under its name).
  void Commit();
  /// Removes the temporary; the final name keeps what it held. Never throws.
  void Discard() noexcept;

  /// The final name.
  [[nodiscard]] const std::string& path() const { return path_; }
  /// Whether Commit() or Discard() has not run yet.
  [[nodiscard]] bool open() const { return fd_ >= 0; }

 private:
  [[noreturn]] void Fail(const std::string& step, int error);
  std::string path_;
  std::string temporary_;
  int fd_{-1};
};

/// Writes `text` to `path` durably (a DurableFile written and committed in one go).
/// Throws OutputError naming the file.
void WriteFileAtomic(const std::string& path, const std::string& text);

/// Gives the file another program wrote at `temporary` (in the directory of `path`) the
/// name `path`, durably: fsync, rename, fsync of the directory. Removes the temporary and
/// throws OutputError naming `path` on a failure.
void PublishFile(const std::string& temporary, const std::string& path);

/// Copies the file `from` to `to` durably (DurableFile). Throws OutputError naming `to`,
/// std::runtime_error naming `from` when it cannot be read.
void CopyFileDurably(const std::string& from, const std::string& to);

/// Removes the temporaries (NAME.partial, NAME.partial.EXT) that a killed command left
/// directly in `dir`. Call only while holding the directory's lock (bench/io/output_dir.h).
void RemoveTemporaries(const std::string& dir);

/// An output file that grows by whole records while a command runs (a batch's
/// episodes.csv): each Append is one write() to the end of the file, checked. A record cut
/// short by a kill is at most the last line, which readers drop.
class AppendFile {
 public:
  /// Opens the existing file `path` for appending. Throws OutputError naming it.
  explicit AppendFile(std::string path);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  /// Appends `text`. Throws OutputError naming the file.
  void Append(const std::string& text);
  /// Closes the file (checked). Throws OutputError naming the file.
  void Close();
  /// The descriptor (-1 once closed), for a forked child to close.
  [[nodiscard]] int fd() const { return fd_; }

 private:
  std::string path_;
  int fd_{-1};
};

/// The identity of a file's bytes: "fnv1a64:" and the 64-bit FNV-1a hash of its content in
/// hex, or "unreadable (REASON)" when it cannot be read.
std::string FileContentHash(const std::string& path);

/// "cannot write 'PATH': REASON" (REASON: strerror(error), with `step` when not a write).
std::string OutputErrorText(const std::string& path, const std::string& step, int error);

}  // namespace deltabench::bench
