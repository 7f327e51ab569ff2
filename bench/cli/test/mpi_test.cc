// MPI ranks: `mpirun -np N deltabench batch ...` writes the bytes of a single-process run,
// with more ranks than episodes too, resumes, and refuses bad input without hanging.
// Skipped when mpirun is not installed or the bench was built without MPI.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/montecarlo/mpi_batch.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Slurp;

std::string FreshDir(const std::string& name) { return test::FreshDir("mpi_test", name); }

bool HaveMpirun() { return std::system("command -v mpirun > /dev/null 2>&1") == 0; }

// exit status of a shell command (stdout and stderr to `log`)
int Shell(const std::string& command, const std::string& log) {
  const int status = std::system((command + " > '" + log + "' 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string Batch(const std::string& out, int episodes, const std::string& extra = "") {
  return std::string("'") + DELTABENCH_BINARY + "' batch configs/hover_arm_payload.ini --episodes " +
         std::to_string(episodes) +
         " --seed 21 --set episode.duration=1 --set episode.settle_time=0.5"
         " --randomize 'payload.mass=uniform(0.1, 0.3)' --quiet --out '" + out + "' " + extra;
}

// CI runs as root; --oversubscribe lets N ranks share fewer cores
std::string Mpirun(int ranks) {
  return "mpirun -np " + std::to_string(ranks) + " --oversubscribe --allow-run-as-root ";
}

class Mpi : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveMpirun()) GTEST_SKIP() << "mpirun not installed";
    if (!HaveMpi()) GTEST_SKIP() << "deltabench built without MPI";
  }
};

void ExpectSameBytes(const std::string& a, const std::string& b) {
  for (const char* f : {"episodes.csv", "summary.json", "summary.md"}) {
    EXPECT_TRUE(test::SameFileBytes(a + "/" + f, b + "/" + f)) << f;
  }
}

TEST_F(Mpi, TwoRanksWriteTheBytesOfASingleProcessRun) {
  const std::string single = FreshDir("single");
  const std::string ranks = FreshDir("np2");
  ASSERT_EQ(Shell(Batch(single, 9, "--jobs 1"), single + ".log"), 0) << Slurp(single + ".log");
  ASSERT_EQ(Shell(Mpirun(2) + Batch(ranks, 9, "--verbose"), ranks + ".log"), 0) << Slurp(ranks + ".log");
  ExpectSameBytes(single, ranks);
  EXPECT_FALSE(fs::exists(ranks + "/mpi_in_flight.txt"));
  const std::string log = Slurp(ranks + ".log");
  EXPECT_NE(log.find("rank 1: "), std::string::npos) << log;
  EXPECT_NE(log.find("9 episodes (9 run now, 0 resumed) on 2 workers"), std::string::npos) << log;
  // the manifest records nothing of the ranks (the single-process batch's bytes)
  EXPECT_EQ(Slurp(ranks + "/manifest.json").find("\"jobs\""), std::string::npos);

  // more ranks than episodes; and a resumed batch
  const std::string few = FreshDir("np3_two_episodes");
  const std::string few_single = FreshDir("two_episodes");
  ASSERT_EQ(Shell(Batch(few_single, 2, "--jobs 1"), few_single + ".log"), 0);
  ASSERT_EQ(Shell(Mpirun(3) + Batch(few, 2), few + ".log"), 0) << Slurp(few + ".log");
  ExpectSameBytes(few_single, few);

  std::string csv = Slurp(ranks + "/episodes.csv");
  csv.erase(csv.find('\n', csv.find('\n') + 1) + 1);  // keep the header and one row
  std::ofstream(ranks + "/episodes.csv") << csv;
  ASSERT_EQ(Shell(Mpirun(2) + Batch(ranks, 9, "--resume"), ranks + ".log"), 0) << Slurp(ranks + ".log");
  ExpectSameBytes(single, ranks);
}

TEST_F(Mpi, BadInputOnRankZeroStopsEveryRank) {
  const std::string dir = FreshDir("occupied");
  ASSERT_EQ(Shell(Batch(dir, 1, "--jobs 1"), dir + ".log"), 0);
  // the directory holds a batch: rank 0 refuses, the waiting ranks are told to stop
  EXPECT_NE(Shell("timeout 60 " + Mpirun(2) + Batch(dir, 1), dir + ".log"), 0);
  const std::string log = Slurp(dir + ".log");
  EXPECT_NE(log.find("already holds a batch"), std::string::npos) << log;
  // reproduce is three MPI passes: refused rather than run wrongly
  const std::string repro = FreshDir("reproduce");
  EXPECT_NE(Shell("timeout 60 " + Mpirun(2) + "'" + DELTABENCH_BINARY +
                      "' reproduce --episodes 1 --quiet --out '" + repro + "'",
                  repro + ".log"),
            0);
  EXPECT_NE(Slurp(repro + ".log").find("does not run over MPI ranks"), std::string::npos)
      << Slurp(repro + ".log");
  EXPECT_FALSE(fs::exists(repro));
}

TEST_F(Mpi, SweepOverTwoRanksWritesTheBytesOfASingleProcessSweep) {
  const std::string sweep_args =
      " sweep configs/hover_arm_payload.ini --sweep payload.mass=0.1,0.2 --sweep "
      "controller=px4,ndob --episodes 3 --seed 5 --set episode.duration=1 "
      "--set episode.settle_time=0.5 --randomize 'wind.speed=uniform(0, 2)' --quiet --out '";
  const std::string one = FreshDir("sweep_one");
  const std::string two = FreshDir("sweep_two");
  ASSERT_EQ(Shell(std::string("'") + DELTABENCH_BINARY + "'" + sweep_args + one + "' --jobs 1",
                  one + ".log"),
            0)
      << Slurp(one + ".log");
  ASSERT_EQ(Shell("timeout 120 " + Mpirun(2) + "'" + DELTABENCH_BINARY + "'" + sweep_args + two + "'",
                  two + ".log"),
            0)
      << Slurp(two + ".log");
  for (const char* file : {"sweep.csv", "sweep.md", "paired.csv"}) {
    ASSERT_TRUE(fs::exists(two + "/" + file)) << file;
    EXPECT_TRUE(test::SameFileBytes(one + "/" + file, two + "/" + file)) << file;
  }
  for (const auto& entry : fs::directory_iterator(one + "/cells")) {
    const std::string name = entry.path().filename().string();
    for (const char* file : {"episodes.csv", "summary.json"}) {
      EXPECT_TRUE(test::SameFileBytes(entry.path().string() + "/" + file,
                                      two + "/cells/" + name + "/" + file))
          << name << "/" << file;
    }
  }
}

}  // namespace
}  // namespace deltabench::bench
