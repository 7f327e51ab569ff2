#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

/// Output directories: one command at a time in each, and each command only in a directory
/// of its own kind.
///
/// A command that writes into DIR first takes an exclusive lock on DIR/.lock (flock, no
/// waiting) and holds it until it ends; a second command on DIR stops with exit code 2 and
/// "DIR is in use by pid N (deltabench batch)". The lock dies with its process, so a killed
/// command never leaves DIR locked; DIR/.lock itself stays (an empty lock is harmless).
namespace deltabench::bench {

/// What an output directory holds: the "kind" of its manifest.json, which every command
/// writes there before any other output (so that a directory left by a kill or a full disk
/// at any point is told by its manifest, never by which of its files happen to be there).
enum class OutputKind {
  kNone,         ///< nothing a command wrote (absent, empty or unrelated files)
  kRun,          ///< `run`: telemetry.csv, summary.json, manifest.json
  kBatch,        ///< `batch` (a whole batch or a shard) and `merge`: episodes.csv, manifest.json
  kSweep,        ///< `sweep`: sweep.csv, sweep.md, cells/
  kReproduce,    ///< `reproduce`: reproduce.md, <experiment>/cells/
  kSnapshot,     ///< `snapshot`: PNG frames (and a video), manifest.json
  kSensitivity,  ///< `sensitivity`: sensitivity.csv, sensitivity.md, design/
  kEnvelope,     ///< `envelope`: envelope.csv, envelope.md, rounds/
  kFalsify,      ///< `falsify`: history.csv, falsify.md, worst_case.events, rounds/
};

/// "a run", "a batch", "a sweep", "a reproduction", "snapshots", "a sensitivity analysis",
/// "a failure envelope", "a falsification" (for messages).
std::string OutputKindName(OutputKind kind);

/// The value of the manifest's "kind" field for `kind`: "run", "batch", "sweep",
/// "reproduce", "snapshot", "sensitivity", "envelope", "falsify" ("" for kNone).
std::string OutputKindKey(OutputKind kind);

/// The kind of what `dir` holds: its manifest.json's "kind"; for a manifest without one (an
/// earlier version's), the key it names its command by; for a directory without a manifest
/// (an earlier version's, or an interrupted merge), the files it holds. kNone for a
/// directory that does not exist or holds nothing a command wrote.
OutputKind DetectOutputKind(const std::string& dir);

/// Writes DIR/manifest.json as `{"kind": KIND, "complete": false, "command_line": [...]}`
/// when DIR has no manifest yet: the first file a command writes into its directory, so
/// that its kind is known before anything else is there. The command replaces it with its
/// whole manifest ("complete": true) once its outputs are written. Throws OutputError.
void WriteStartManifest(const std::string& dir, OutputKind kind,
                        const std::vector<std::string>& command_line);

/// Writes DIR/manifest.json as `{"kind": KIND, "complete": true, "command_line": [...]}`:
/// the last file of a command whose manifest says no more than that (`reproduce`,
/// `snapshot`). Throws OutputError.
void WriteKindManifest(const std::string& dir, OutputKind kind,
                       const std::vector<std::string>& command_line);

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
  friend class StagedOutputDir;  // swaps the descriptor with its own when it swaps DIR
  std::string dir_;
  mutable int fd_{-1};
};

/// A directory's next contents, written whole beside it before they take its place (what
/// `run --out DIR` does, so that a failed re-run leaves the previous run's complete set):
/// DIR.partial beside the directory DIR names (symbolic links resolved; what a killed command
/// left there removed first), with a lock of its own; DIR/.next.partial where DIR's parent
/// cannot be written (its files then renamed in one by one, below).
/// Replace() then swaps it in for DIR in one step (renameat2 RENAME_EXCHANGE), so that DIR
/// names its old set or its new one, never a mix, and removes the old set. Where DIR holds
/// entries that are not the command's (`own` says which are), is this process's working
/// directory (or above it), or the file system cannot exchange directories, the new files
/// are renamed into DIR one by one instead: DIR's manifest.json is removed first and the
/// new one renamed last, so that a DIR with a manifest holds a whole record. Destroyed
/// without Replace(), it removes DIR.partial.
class StagedOutputDir {
 public:
  /// DIR.partial for the directory that `dir_lock` holds (LockOutputDir). Once the sets are
  /// swapped, `dir_lock` holds the lock of the directory in DIR's place.
  StagedOutputDir(std::shared_ptr<const OutputDirLock> dir_lock, const std::string& command);
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  /// DIR.partial, where the new set is written.
  [[nodiscard]] const std::string& path() const { return staging_; }
  /// Puts the staged set in DIR's place (above). `own(name)`: whether an entry of DIR named
  /// so is one the command writes (replaced by the new set, or removed with the old one).
  /// Throws OutputError naming DIR; on a failure DIR keeps what it held (in the one-by-one
  /// case: what it held without its manifest, or the new set's files before the manifest).
  void Replace(const std::function<bool(const std::string& name)>& own);

 private:
  void ReplaceFileByFile(const std::function<bool(const std::string& name)>& own);
  std::shared_ptr<const OutputDirLock> dir_lock_;
  std::string dir_;
  std::string staging_;
  std::unique_ptr<OutputDirLock> lock_;
  bool inside_{false};  ///< staged in DIR/.next.partial: no room beside DIR
  bool replaced_{false};
};

}  // namespace deltabench::bench
