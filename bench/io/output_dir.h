#pragma once

#include <memory>
#include <string>

/// Output directories: one command at a time in each, and each command only in a directory
/// of its own kind.
///
/// A command that writes into DIR first takes an exclusive lock on DIR/.lock (flock, no
/// waiting) and holds it until it ends; a second command on DIR stops with exit code 2 and
/// "DIR is in use by pid N (deltabench batch)". The lock dies with its process, so a killed
/// command never leaves DIR locked; DIR/.lock itself stays (an empty lock is harmless).
namespace deltabench::bench {

/// What an output directory holds, told from the files each command writes there.
enum class OutputKind {
  kNone,       ///< nothing a command wrote (absent, empty or unrelated files)
  kRun,        ///< `run`: telemetry.csv, summary.json, manifest.json
  kBatch,      ///< `batch` (a whole batch or a shard) and `merge`: episodes.csv, manifest.json
  kSweep,      ///< `sweep`: sweep.csv, sweep.md, cells/
  kReproduce,  ///< `reproduce`: reproduce.md, <experiment>/cells/
  kSnapshot,   ///< `snapshot`: PNG frames (and a video), no manifest
  kSensitivity,  ///< `sensitivity`: sensitivity.csv, sensitivity.md, design/
  kEnvelope,     ///< `envelope`: envelope.csv, envelope.md, rounds/
  kFalsify,      ///< `falsify`: history.csv, falsify.md, worst_case.events, rounds/
};

/// "a run", "a batch", "a sweep", "a reproduction", "snapshots", "a sensitivity analysis",
/// "a failure envelope", "a falsification" (for messages).
std::string OutputKindName(OutputKind kind);

/// The kind of what `dir` holds (kNone for a directory that does not exist).
OutputKind DetectOutputKind(const std::string& dir);

class OutputDirLock;

/// Locks the output directory `dir` for this process, as long as a copy of the returned
/// pointer lives: creates `dir` (PrepareOutputDir), locks DIR/.lock and writes this
/// process's pid and `command` into it, checks that the directory holds nothing of another
/// kind than `kind` (kNone: any kind accepted) and removes the temporaries a killed command
/// left there. A directory this process holds already is not locked again (the same lock
/// is shared; the kind is checked again). Throws InputError "--out DIR is in use by pid N
/// (deltabench CMD)" when another process holds the lock, and "--out DIR holds the outputs
/// of a batch; deltabench run writes those of a run ..." for a directory of another kind.
std::shared_ptr<const OutputDirLock> LockOutputDir(const std::string& dir, OutputKind kind,
                                                   const std::string& command);

/// The lock of one output directory, held for the life of the object (LockOutputDir).
class OutputDirLock {
 public:
  OutputDirLock(const std::string& dir, const std::string& command);
  ~OutputDirLock();
  OutputDirLock(const OutputDirLock&) = delete;
  OutputDirLock& operator=(const OutputDirLock&) = delete;

  /// The lock's descriptor (for forked children to close; it is close-on-exec).
  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  int fd_{-1};
};

}  // namespace deltabench::bench
