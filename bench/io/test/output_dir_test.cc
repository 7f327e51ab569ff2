// Output directories: what each command's files make of a directory, one command at a time
// in each (the lock), and a directory of another kind refused.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/io/output_dir.h"
#include "tests/test_files.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) { return test::EmptyDir("output_dir_test", name); }

void Put(const fs::path& p, const std::string& text = "x") { std::ofstream(p) << text; }

// The kind of a fresh directory holding `files` (a name ending in '/' is a directory).
OutputKind KindOf(const std::string& name, std::initializer_list<std::string> files) {
  const fs::path d = Dir(name);
  for (const std::string& f : files) {
    if (!f.empty() && f.back() == '/') {
      fs::create_directories(d / f);
    } else {
      fs::create_directories((d / f).parent_path());
      Put(d / f);
    }
  }
  return DetectOutputKind(d.string());
}

TEST(OutputDirTest, KindsAreToldFromTheManifestOrTheFilesEachCommandWrites) {
  EXPECT_EQ(DetectOutputKind((test::FreshDir("output_dir_test", "absent")).string()),
            OutputKind::kNone);
  EXPECT_EQ(KindOf("empty", {}), OutputKind::kNone);
  EXPECT_EQ(KindOf("unrelated", {"notes.txt"}), OutputKind::kNone);
  EXPECT_EQ(KindOf("run", {"telemetry.csv", "summary.json", "manifest.json"}), OutputKind::kRun);
  EXPECT_EQ(KindOf("batch", {"episodes.csv", "manifest.json"}), OutputKind::kBatch);
  EXPECT_EQ(KindOf("sweep", {"sweep.csv", "cells/"}), OutputKind::kSweep);
  EXPECT_EQ(KindOf("reproduce", {"reproduce.md"}), OutputKind::kReproduce);
  EXPECT_EQ(KindOf("reproduce_cells", {"exp1_mass/cells/"}), OutputKind::kReproduce);
  EXPECT_EQ(KindOf("snapshot", {"snapshot_t001.000.png"}), OutputKind::kSnapshot);
  EXPECT_EQ(KindOf("video", {"frames.mp4"}), OutputKind::kSnapshot);
  EXPECT_EQ(KindOf("sensitivity", {"sensitivity.csv", "design/"}), OutputKind::kSensitivity);
  EXPECT_EQ(KindOf("envelope", {"envelope.csv", "rounds/"}), OutputKind::kEnvelope);
  EXPECT_EQ(KindOf("falsify", {"history.csv", "worst_case.events"}), OutputKind::kFalsify);
  // a manifest names what wrote it by its top-level key
  const fs::path m = Dir("manifest_key");
  Put(m / "manifest.json", "{\n  \"envelope\": {}\n}\n");
  EXPECT_EQ(DetectOutputKind(m.string()), OutputKind::kEnvelope);

  // the manifest's "kind" decides, whatever files happen to be there: a sensitivity analysis
  // stopped between its plot and its table is one
  const fs::path k = Dir("manifest_kind");
  fs::create_directories(k / "design");
  Put(k / "sensitivity_base_rmse.png");
  Put(k / "manifest.json", "{\n  \"kind\": \"sensitivity\",\n  \"complete\": false\n}\n");
  EXPECT_EQ(DetectOutputKind(k.string()), OutputKind::kSensitivity);
  const fs::path w = Dir("start_manifest");
  WriteStartManifest(w.string(), OutputKind::kSnapshot, {"deltabench", "snapshot", "a\"b"});
  EXPECT_EQ(DetectOutputKind(w.string()), OutputKind::kSnapshot);
  EXPECT_EQ(ReadFileText((w / "manifest.json").string()),
            "{\n  \"kind\": \"snapshot\",\n  \"complete\": false,\n  \"command_line\": "
            "[\"deltabench\", \"snapshot\", \"a\\\"b\"]\n}\n");
  for (const OutputKind kind :
       {OutputKind::kRun, OutputKind::kBatch, OutputKind::kSweep, OutputKind::kReproduce,
        OutputKind::kSensitivity, OutputKind::kEnvelope, OutputKind::kFalsify}) {
    const fs::path d = Dir("kind_" + OutputKindKey(kind));
    WriteKindManifest(d.string(), kind, {});
    EXPECT_EQ(DetectOutputKind(d.string()), kind) << OutputKindKey(kind);
  }

  EXPECT_EQ(OutputKindName(OutputKind::kBatch), "a batch");
  EXPECT_EQ(OutputKindName(OutputKind::kFalsify), "a falsification");
  EXPECT_EQ(OutputKindName(OutputKind::kNone), "nothing");
}

TEST(OutputDirTest, TheLockKeepsASecondCommandOutNamingTheHolder) {
  const fs::path d = Dir("lock");
  {
    const OutputDirLock first(d.string(), "batch");
    EXPECT_GE(first.fd(), 0);
    EXPECT_EQ(first.dir(), d.string());
    EXPECT_EQ(test::Slurp(d / ".lock"), std::to_string(::getpid()) + " deltabench batch\n");
    // another open file of the lock, as another process would hold it
    try {
      const OutputDirLock second(d.string(), "run");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "--out " + d.string() + " is in use by pid " +
                                           std::to_string(::getpid()) +
                                           " (deltabench batch); wait for it to end or choose "
                                           "another output directory");
    }
  }
  // released with its holder; the lock file stays
  const OutputDirLock again(d.string(), "run");
  EXPECT_TRUE(fs::exists(d / ".lock"));
}

TEST(OutputDirTest, LockOutputDirSharesItsLockAndRefusesAnotherKind) {
  const fs::path d = Dir("kinds") / "out";
  const auto lock = LockOutputDir(d.string(), OutputKind::kRun, "run");
  EXPECT_TRUE(fs::is_directory(d));
  EXPECT_EQ(LockOutputDir(d.string(), OutputKind::kRun, "run"), lock);  // held already
  Put(d / "episodes.csv");
  try {
    (void)LockOutputDir(d.string(), OutputKind::kRun, "run");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--out " + d.string() +
                  " holds the outputs of a batch; deltabench run writes those of a run and would "
                  "overwrite or mix with them: choose another output directory");
  }
  EXPECT_EQ(LockOutputDir(d.string(), OutputKind::kBatch, "batch"), lock);
  EXPECT_EQ(LockOutputDir(d.string(), OutputKind::kNone, "merge"), lock);  // any kind
}

TEST(OutputDirTest, LockingRemovesWhatAKilledCommandLeft) {
  const fs::path d = Dir("leftovers");
  Put(d / ("summary.json" + std::string(kTemporarySuffix)));
  Put(d / "summary.json");
  const auto lock = LockOutputDir(d.string(), OutputKind::kRun, "run");
  EXPECT_FALSE(fs::exists(d / "summary.json.partial"));
  EXPECT_TRUE(fs::exists(d / "summary.json"));
}

// A staged set takes the place of the directory whole (the old set removed, the lock still
// held: a second command is refused); beside files that are not the command's it is renamed
// in file by file, the manifest last, and those files stay.
TEST(OutputDirTest, StagedDirectoryTakesThePlaceOfTheOldOne) {
  const fs::path d = Dir("staged") / "out";
  const auto lock = LockOutputDir(d.string(), OutputKind::kRun, "run");
  Put(d / "summary.json", "old");
  Put(d / "telemetry.csv", "old");
  Put(d / "manifest.json", "old");
  const auto own = [](const std::string& name) { return name != "notes.txt"; };
  {
    StagedOutputDir staged(lock, "run");
    EXPECT_EQ(staged.path(), fs::weakly_canonical(d).string() + ".partial");
    Put(fs::path(staged.path()) / "summary.json", "new");
    Put(fs::path(staged.path()) / "manifest.json", "new");
    staged.Replace(own);
  }
  EXPECT_EQ(ReadFileText((d / "summary.json").string()), "new");
  EXPECT_EQ(ReadFileText((d / "manifest.json").string()), "new");
  EXPECT_FALSE(fs::exists(d / "telemetry.csv"));  // the old set's, gone with it
  EXPECT_FALSE(fs::exists(d.string() + ".partial"));
  EXPECT_THROW(OutputDirLock(d.string(), "run"), InputError);  // still this process's

  Put(d / "notes.txt", "mine");
  {
    StagedOutputDir staged(lock, "run");
    Put(fs::path(staged.path()) / "telemetry.csv", "newer");
    Put(fs::path(staged.path()) / "manifest.json", "newer");
    staged.Replace(own);
  }
  EXPECT_EQ(ReadFileText((d / "notes.txt").string()), "mine");
  EXPECT_EQ(ReadFileText((d / "telemetry.csv").string()), "newer");
  EXPECT_EQ(ReadFileText((d / "manifest.json").string()), "newer");
  EXPECT_FALSE(fs::exists(d / "summary.json"));
  EXPECT_FALSE(fs::exists(d.string() + ".partial"));

  // destroyed without Replace: DIR as it was, nothing beside
  {
    StagedOutputDir staged(lock, "run");
    Put(fs::path(staged.path()) / "manifest.json", "lost");
  }
  EXPECT_EQ(ReadFileText((d / "manifest.json").string()), "newer");
  EXPECT_FALSE(fs::exists(d.string() + ".partial"));
}

}  // namespace
}  // namespace deltabench::bench
