// The process boundary (child_process.h) and external tools (subprocess.h): how a child
// ended, told apart and described; a tool's exit status and what it said on stderr.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "bench/io/child_process.h"
#include "bench/io/subprocess.h"
#include "tests/test_files.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

TEST(ChildProcessTest, ABodyThatReturnsGivesItsResult) {
  const std::string big(1 << 20, 'x');  // more than a pipe holds at once
  const ChildEnd end = RunInChild([&]() { return big + "end"; }, 30.0, "db-io-test");
  ASSERT_TRUE(end.returned) << end.Describe();
  EXPECT_EQ(end.result, big + "end");
  EXPECT_EQ(end.Describe(), "");
  EXPECT_FALSE(end.timed_out);
  EXPECT_EQ(end.signal, 0);
}

TEST(ChildProcessTest, TheChildIsDisposableAndThisProcessIsNot) {
  EXPECT_FALSE(ProcessIsDisposable());
  const ChildEnd end =
      RunInChild([]() { return std::string(ProcessIsDisposable() ? "disposable" : "not"); }, 30.0,
                 "db-io-test");
  ASSERT_TRUE(end.returned);
  EXPECT_EQ(end.result, "disposable");
  EXPECT_FALSE(ProcessIsDisposable());
}

TEST(ChildProcessTest, ACrashIsASignalOfItsOwn) {
  const ChildEnd end = RunInChild(
      []() -> std::string {
        std::raise(SIGSEGV);
        return "unreached";
      },
      30.0, "db-io-test");
  EXPECT_FALSE(end.returned);
  EXPECT_EQ(end.signal, SIGSEGV);
  EXPECT_FALSE(end.from_outside);
  EXPECT_EQ(end.Describe().rfind("was killed by signal 11 (", 0), 0u) << end.Describe();
  EXPECT_EQ(end.Describe().find("from outside"), std::string::npos) << end.Describe();
  EXPECT_TRUE(IsFaultSignal(SIGSEGV));
  EXPECT_TRUE(IsFaultSignal(SIGABRT));
  EXPECT_FALSE(IsFaultSignal(SIGKILL));
  EXPECT_FALSE(IsFaultSignal(SIGTERM));
}

TEST(ChildProcessTest, AKillIsFromOutside) {
  const ChildEnd end = RunInChild(
      []() -> std::string {
        ::kill(::getpid(), SIGKILL);
        return "unreached";
      },
      30.0, "db-io-test");
  EXPECT_FALSE(end.returned);
  EXPECT_EQ(end.signal, SIGKILL);
  EXPECT_TRUE(end.from_outside);
  EXPECT_NE(end.Describe().find(", from outside"), std::string::npos) << end.Describe();
}

TEST(ChildProcessTest, AnExitBeforeTheEndIsNotAResult) {
  const ChildEnd end = RunInChild(
      []() -> std::string {
        ::_exit(0);
        return "unreached";
      },
      30.0, "db-io-test");
  EXPECT_FALSE(end.returned);
  EXPECT_EQ(end.exit_status, 0);
  EXPECT_EQ(end.Describe(), "exited with status 0 before it finished");
}

TEST(ChildProcessTest, AHangIsKilledAtItsTimeLimit) {
  const auto start = std::chrono::steady_clock::now();
  const ChildEnd end = RunInChild(
      []() -> std::string {
        std::this_thread::sleep_for(std::chrono::seconds(60));
        return "unreached";
      },
      0.3, "db-io-test");
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_FALSE(end.returned);
  EXPECT_TRUE(end.timed_out);
  EXPECT_EQ(end.Describe(), "ran past its time limit and was killed");
  EXPECT_LT(waited, 30.0);
}

// A child that forks a process holding its pipe: the parent waits for the child, not for
// the pipe's end, gets its result, and the forked process ends with the child's group.
TEST(ChildProcessTest, AProcessTheChildForksNeitherHoldsTheParentNorOutlivesIt) {
  int pids[2];
  ASSERT_EQ(::pipe(pids), 0);
  const ChildEnd end = RunInChild(
      [&]() -> std::string {
        const pid_t sleeper = ::fork();
        if (sleeper == 0) {
          std::this_thread::sleep_for(std::chrono::seconds(600));
          ::_exit(0);
        }
        (void)!::write(pids[1], &sleeper, sizeof sleeper);
        return "done";
      },
      20.0, "db-io-test");
  ::close(pids[1]);
  pid_t sleeper = -1;
  ASSERT_EQ(::read(pids[0], &sleeper, sizeof sleeper), static_cast<ssize_t>(sizeof sleeper));
  ::close(pids[0]);
  EXPECT_TRUE(end.returned) << end.Describe();
  EXPECT_FALSE(end.timed_out);
  EXPECT_EQ(end.result, "done");
  // gone, or a zombie its new parent has not reaped yet
  bool ended = false;
  for (int i = 0; i < 1000 && !ended; ++i) {
    std::string state;
    std::ifstream stat("/proc/" + std::to_string(sleeper) + "/stat");
    std::getline(stat, state);
    const std::size_t paren = state.rfind(')');
    ended = paren == std::string::npos || state.compare(paren + 2, 1, "Z") == 0;
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(ended) << "the forked process " << sleeper << " outlived the child";
}

TEST(SubprocessTest, FindOnPathLooksInThePathsDirectories) {
  const std::string sh = FindOnPath("sh");
  ASSERT_FALSE(sh.empty());
  EXPECT_EQ(::access(sh.c_str(), X_OK), 0);
  EXPECT_EQ(fs::path(sh).filename(), "sh");
  EXPECT_EQ(FindOnPath("deltabench-no-such-tool"), "");
}

TEST(SubprocessTest, RunToolReportsItsStatusAndStderr) {
  const fs::path d = test::EmptyDir("subprocess_test", "tool");
  const std::string log = (d / "tool.log").string();
  const std::string sh = FindOnPath("sh");
  ASSERT_FALSE(sh.empty());
  const ToolRun failed = RunTool({sh, "-c", "echo to-stdout; echo 'bad input' >&2; exit 3"}, log);
  EXPECT_TRUE(failed.started);
  EXPECT_FALSE(failed.ok);
  EXPECT_EQ(failed.log, "bad input\n");  // stdout goes to /dev/null
  EXPECT_FALSE(fs::exists(log));
  const ToolRun ok = RunTool({sh, "-c", "exit 0"}, log);
  EXPECT_TRUE(ok.started);
  EXPECT_TRUE(ok.ok);
  EXPECT_EQ(ok.log, "");
  const ToolRun none = RunTool({(d / "no-such-program").string()}, log);
  EXPECT_FALSE(none.started);
  EXPECT_FALSE(none.ok);
  EXPECT_FALSE(fs::exists(log));
}

}  // namespace
}  // namespace deltabench::bench
