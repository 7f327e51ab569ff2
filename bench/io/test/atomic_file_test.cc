// Durable output files: a name holds its complete new bytes or what it held before, the
// temporary NAME.partial never outlives a failure, and every error names the file.

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "tests/test_files.h"

namespace deltabench::bench {
namespace {

// Every fsync of this test binary, recorded while `g_watched` names a file: whether it synced
// a directory and what the watched name held at that moment (so a test sees the order of the
// durable write's steps: the file's bytes synced before its name changes, the directory
// after). This binary's own fsync is the one its durable writes call; it forwards to libc's.
struct Sync {
  bool directory;
  std::string name_held;
};
const char* g_watched = nullptr;
std::vector<Sync> g_syncs;

}  // namespace
}  // namespace deltabench::bench

extern "C" int fsync(int fd) {
  using Fn = int (*)(int);
  static const Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "fsync"));
  using deltabench::bench::g_watched;
  if (g_watched != nullptr) {
    struct stat st {};
    const bool directory = ::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode);
    std::ifstream in(g_watched, std::ios::binary);
    deltabench::bench::g_syncs.push_back(
        {directory, std::string(std::istreambuf_iterator<char>(in), {})});
  }
  return real(fd);
}

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Slurp;

fs::path Dir(const std::string& name) { return test::EmptyDir("atomic_file_test", name); }

void Put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

TEST(AtomicFileTest, WritesTheCompleteBytesAndLeavesNoTemporary) {
  const fs::path d = Dir("write");
  const std::string path = (d / "summary.json").string();
  const std::string bytes("{\"a\": 1}\n\0tail", 14);
  WriteFileAtomic(path, bytes);
  EXPECT_EQ(Slurp(path), bytes);
  EXPECT_FALSE(fs::exists(path + kTemporarySuffix));
  // a second write replaces the whole file, a shorter one included
  WriteFileAtomic(path, "x");
  EXPECT_EQ(Slurp(path), "x");
  EXPECT_FALSE(fs::exists(path + kTemporarySuffix));
}

TEST(AtomicFileTest, NameKeepsWhatItHeldUntilCommit) {
  const fs::path d = Dir("commit");
  const std::string path = (d / "table.csv").string();
  Put(path, "old bytes\n");
  {
    DurableFile f(path);
    EXPECT_TRUE(f.open());
    EXPECT_EQ(f.path(), path);
    f.Write("new ");
    f.Write(std::string("bytes\n"));
    // the bytes are in the temporary; the name still has the old ones
    EXPECT_TRUE(fs::exists(path + ".partial"));
    EXPECT_EQ(Slurp(path + ".partial"), "new bytes\n");
    EXPECT_EQ(Slurp(path), "old bytes\n");
    f.Commit();
    EXPECT_FALSE(f.open());
  }
  EXPECT_EQ(Slurp(path), "new bytes\n");
  EXPECT_FALSE(fs::exists(path + ".partial"));
}

TEST(AtomicFileTest, DestroyedOrDiscardedWithoutCommitLeavesTheNameAsItWas) {
  const fs::path d = Dir("discard");
  const std::string path = (d / "manifest.json").string();
  Put(path, "before");
  try {
    DurableFile f(path);
    f.Write("half of a fi");
    throw std::runtime_error("killed mid-write");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Slurp(path), "before");
  EXPECT_FALSE(fs::exists(path + ".partial"));
  {
    DurableFile f(path);
    f.Write("dropped");
    f.Discard();
    EXPECT_FALSE(f.open());
    EXPECT_FALSE(fs::exists(path + ".partial"));
  }
  EXPECT_EQ(Slurp(path), "before");
  // a new file that is never committed never appears
  const std::string fresh = (d / "never.json").string();
  { DurableFile f(fresh); }
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_FALSE(fs::exists(fresh + ".partial"));
}

TEST(AtomicFileTest, FailureRemovesTheTemporaryAndNamesTheFile) {
  const fs::path d = Dir("failure");
  // the name is a directory: the temporary is written, the rename fails
  const std::string onto_dir = (d / "taken").string();
  fs::create_directories(onto_dir);
  try {
    WriteFileAtomic(onto_dir, "bytes");
    ADD_FAILURE() << "no error";
  } catch (const OutputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("cannot write '" + onto_dir + "' (renaming '" + onto_dir + ".partial'", 0),
              0u)
        << msg;
  }
  EXPECT_FALSE(fs::exists(onto_dir + ".partial"));
  EXPECT_TRUE(fs::is_directory(onto_dir));
  // no directory to hold it: the temporary cannot even be created
  const std::string nowhere = (d / "missing" / "file.csv").string();
  try {
    WriteFileAtomic(nowhere, "bytes");
    ADD_FAILURE() << "no error";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()),
              OutputErrorText(nowhere, "creating '" + nowhere + ".partial'", ENOENT));
  }
  EXPECT_FALSE(fs::exists(nowhere + ".partial"));
  EXPECT_EQ(OutputErrorText("out/x.json", "", ENOSPC),
            "cannot write 'out/x.json': No space left on device");
  EXPECT_EQ(OutputErrorText("out/x.json", "fsync", EIO),
            "cannot write 'out/x.json' (fsync): Input/output error");
}

// The durable write's two fsyncs, in their order: the temporary's bytes before the rename
// (the name still holds its old bytes), the directory after it (the name holds the new
// ones). Without either, a power cut can leave the name empty or as it was; the fault suite
// sees only that an fsync which happens and fails is reported.
TEST(AtomicFileTest, CommitAndPublishSyncTheBytesThenTheDirectory) {
  const fs::path d = Dir("sync");
  const std::string path = (d / "summary.json").string();
  Put(path, "old");
  const std::string video = (d / "episode.mp4").string();
  Put(video + ".partial.mp4", "frames");
  for (const bool publish : {false, true}) {
    const std::string& name = publish ? video : path;
    g_syncs.clear();
    g_watched = name.c_str();
    if (publish) {
      PublishFile(video + ".partial.mp4", video);
    } else {
      WriteFileAtomic(path, "new");
    }
    g_watched = nullptr;
    ASSERT_EQ(g_syncs.size(), 2u) << name;
    EXPECT_FALSE(g_syncs[0].directory) << name;
    EXPECT_EQ(g_syncs[0].name_held, publish ? "" : "old") << name;
    EXPECT_TRUE(g_syncs[1].directory) << name;
    EXPECT_EQ(g_syncs[1].name_held, publish ? "frames" : "new") << name;
  }
}

TEST(AtomicFileTest, PublishCopyAndReadBack) {
  const fs::path d = Dir("publish");
  const std::string video = (d / "episode.mp4").string();
  const std::string temporary = video + ".partial.mp4";
  Put(temporary, "frames");
  PublishFile(temporary, video);
  EXPECT_EQ(Slurp(video), "frames");
  EXPECT_FALSE(fs::exists(temporary));
  EXPECT_THROW(PublishFile((d / "no_such.partial").string(), (d / "never").string()), OutputError);
  EXPECT_FALSE(fs::exists(d / "never"));

  const std::string copy = (d / "copy.mp4").string();
  CopyFileDurably(video, copy);
  EXPECT_EQ(Slurp(copy), "frames");
  EXPECT_EQ(ReadFileText(copy), "frames");
  try {
    (void)ReadFileText((d / "absent.txt").string());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "absent.txt").string()), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)ReadFileText(d.string()), std::runtime_error);  // a directory
  EXPECT_THROW(CopyFileDurably((d / "absent.txt").string(), copy), std::runtime_error);
  EXPECT_EQ(Slurp(copy), "frames");
}

// An input file is read only when it is a regular file, and at most max_bytes of it: a FIFO
// (which would wait for a writer), a device or a directory is refused before anything is
// read, naming the path and what it is.
TEST(AtomicFileTest, ReadFileTextReadsOnlyRegularFilesUpToItsCap) {
  const fs::path d = Dir("not_regular");
  const std::string fifo = (d / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const auto error = [](const std::string& path, std::size_t cap) {
    try {
      (void)ReadFileText(path, cap);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  const std::size_t any = static_cast<std::size_t>(-1);
  EXPECT_EQ(error(fifo, any), "'" + fifo + "' is not a regular file (a FIFO)");
  EXPECT_EQ(error("/dev/zero", any), "'/dev/zero' is not a regular file (a character device)");
  EXPECT_EQ(error(d.string(), any), "'" + d.string() + "' is not a regular file (a directory)");
  EXPECT_EQ(NotRegularFileProblem(fifo), "'" + fifo + "' is not a regular file (a FIFO)");
  const std::string file = (d / "ten.txt").string();
  Put(file, "0123456789");
  EXPECT_EQ(NotRegularFileProblem(file), "");
  EXPECT_EQ(NotRegularFileProblem((d / "absent").string()), "");
  EXPECT_EQ(ReadFileText(file, 10), "0123456789");
  EXPECT_EQ(error(file, 9),
            "'" + file + "' is larger than 9 bytes, the most read from an input file");
}

TEST(AtomicFileTest, RemoveTemporariesTakesOnlyTheTemporaries) {
  const fs::path d = Dir("temporaries");
  for (const char* name : {"a.csv.partial", "b.mp4.partial.mp4", "keep.csv", "keep.partial_not"}) {
    Put(d / name, "x");
  }
  fs::create_directories(d / "sub.partial");  // a directory is not a temporary file
  RemoveTemporaries(d.string());
  EXPECT_FALSE(fs::exists(d / "a.csv.partial"));
  EXPECT_FALSE(fs::exists(d / "b.mp4.partial.mp4"));
  EXPECT_TRUE(fs::exists(d / "keep.csv"));
  EXPECT_TRUE(fs::exists(d / "keep.partial_not"));
  EXPECT_TRUE(fs::is_directory(d / "sub.partial"));
  RemoveTemporaries((d / "no_such_dir").string());  // nothing to do, no error
}

TEST(AtomicFileTest, AppendFileAddsWholeRecords) {
  const fs::path d = Dir("append");
  const std::string path = (d / "episodes.csv").string();
  Put(path, "index,seed\n");
  {
    AppendFile f(path);
    EXPECT_GE(f.fd(), 0);
    f.Append("0,1\n");
    f.Append("1,2\n");
    f.Close();
    EXPECT_EQ(f.fd(), -1);
  }
  EXPECT_EQ(Slurp(path), "index,seed\n0,1\n1,2\n");
  try {
    AppendFile missing((d / "absent.csv").string());
    ADD_FAILURE() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.csv"), std::string::npos) << e.what();
  }
}

TEST(AtomicFileTest, ContentHashIsTheBytesFnv1a) {
  const fs::path d = Dir("hash");
  Put(d / "empty", "");
  Put(d / "a", "a");
  Put(d / "a2", "a");
  EXPECT_EQ(FileContentHash((d / "empty").string()), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(FileContentHash((d / "a").string()), "fnv1a64:af63dc4c8601ec8c");
  EXPECT_EQ(FileContentHash((d / "a").string()), FileContentHash((d / "a2").string()));
  EXPECT_EQ(FileContentHash((d / "none").string()).rfind("unreadable (", 0), 0u);
}

TEST(AtomicFileTest, PrepareOutputDirCreatesParentsOrNamesTheDirectory) {
  const fs::path d = Dir("prepare");
  PrepareOutputDir((d / "a" / "b" / "c").string());
  EXPECT_TRUE(fs::is_directory(d / "a" / "b" / "c"));
  Put(d / "file", "x");
  try {
    PrepareOutputDir((d / "file" / "sub").string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((d / "file" / "sub").string()), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace deltabench::bench
