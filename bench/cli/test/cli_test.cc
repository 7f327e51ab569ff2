// The deltabench command as a user types it: help, version, kin, exit codes.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "bench/cli/cli.h"
#include "bench/cli/commands.h"
#include "bench/cli/interrupt.h"
#include "bench/io/errors.h"
#include "kinematics/delta_kinematics.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

using test::Cli;

Eigen::Vector3d FirstLine(const std::string& text) {
  std::istringstream in(text.substr(0, text.find('\n')));
  Eigen::Vector3d v;
  in >> v.x() >> v.y() >> v.z();
  EXPECT_TRUE(in) << text;
  return v;
}

TEST(CliTest, HelpAndVersion) {
  test::CliResult r = Cli({"--help"});
  EXPECT_EQ(r.code, kExitOk);
  for (const char* cmd : {"kin", "sim", "keys", "demo"}) {
    EXPECT_NE(r.out.find(std::string("  ") + cmd), std::string::npos) << cmd;
  }
  r = Cli({"--version"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_EQ(r.out.rfind("deltabench 0.1.0 (", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("Bullet 3.24"), std::string::npos) << r.out;
  r = Cli({"kin", "--help"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_NE(r.out.find("--fk"), std::string::npos);
}

// Every command's line of --help holds its whole name, then at least two spaces, then its
// summary (a fixed column of 10 once printed "sensitivitSobol indices").
TEST(CliTest, HelpListsEveryCommandWholeBeforeItsSummary) {
  const test::CliResult r = Cli({"--help"});
  ASSERT_EQ(r.code, kExitOk);
  for (const CommandInfo& c : Commands()) {
    const std::string name = c.name;
    const std::size_t at = r.out.find("\n  " + name + "  ");
    ASSERT_NE(at, std::string::npos) << name << "\n" << r.out;
    const std::size_t eol = r.out.find('\n', at + 1);
    const std::string line = r.out.substr(at + 1, eol - at - 1);
    EXPECT_EQ(line.substr(line.find_first_not_of(' ', 2 + name.size())), c.summary) << line;
  }
  EXPECT_EQ(r.out.find("sensitivitSobol"), std::string::npos) << r.out;
}

// The line SIGINT and SIGTERM print: the directory and the command that finishes it, the
// arguments quoted as a shell reads them back.
TEST(CliTest, InterruptNoticeNamesTheDirectoryAndTheResumeCommand) {
  EXPECT_EQ(ShellQuoted({"batch", "a b.ini", "--randomize", "payload.mass=uniform(0.1, 0.3)",
                         "it's", "--out", "out/b"}),
            "batch 'a b.ini' --randomize 'payload.mass=uniform(0.1, 0.3)' 'it'\\''s' --out out/b");
  EXPECT_EQ(OptionValue({"x.ini", "--out", "a", "--seed", "2"}, "out"), "a");
  EXPECT_EQ(OptionValue({"x.ini", "--out=b"}, "out"), "b");
  EXPECT_EQ(OptionValue({"x.ini"}, "out"), "");
  {
    const InterruptNotice batch("batch", {"x.ini", "--episodes", "3", "--out", "out/b"}, "out/b",
                                true);
    EXPECT_EQ(batch.sigint_line(),
              "deltabench batch: interrupted by SIGINT; out/b holds what was finished, no file "
              "half-written; `deltabench batch x.ini --episodes 3 --out out/b --resume` "
              "finishes it\n");
  }
  const InterruptNotice resumed("sweep", {"x.ini", "--resume", "--out", "s"}, "s", true);
  EXPECT_NE(resumed.sigint_line().find("`deltabench sweep x.ini --resume --out s` finishes it"),
            std::string::npos)
      << resumed.sigint_line();
  const InterruptNotice run("run", {"x.ini", "--out", "r"}, "r", false);
  EXPECT_NE(run.sigint_line().find("deltabench run: interrupted by SIGINT; no file in r is "
                                   "half-written"),
            std::string::npos)
      << run.sigint_line();
}

TEST(CliTest, UnknownCommandAndOptionExitTwo) {
  test::CliResult r = Cli({"fly"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "error: unknown command 'fly' (see deltabench --help)\n");
  r = Cli({"kin", "--fast"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("unrecognised option '--fast'"), std::string::npos) << r.err;
}

TEST(CliTest, KinForwardFirstLineIsTheAnswer) {
  const test::CliResult r = Cli({"kin", "--fk", "0.35,0.35,0.35"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const kinematics::DeltaKinematics kin{kinematics::DeltaGeometry{}};
  const Eigen::Vector3d expected = kin.Forward(Eigen::Vector3d::Constant(0.35));
  EXPECT_LT((FirstLine(r.out) - expected).norm(), 1e-9);
  EXPECT_NE(r.out.find("# Jacobian"), std::string::npos);
  EXPECT_NE(r.out.find("# condition number"), std::string::npos);
  EXPECT_NE(r.out.find("# distance to the workspace boundary"), std::string::npos);
}

TEST(CliTest, KinInverseRoundTripsForward) {
  const test::CliResult f = Cli({"kin", "--fk", "0.2,0.5,0.3"});
  ASSERT_EQ(f.code, kExitOk) << f.err;
  const Eigen::Vector3d p = FirstLine(f.out);
  char arg[128];
  std::snprintf(arg, sizeof arg, "%.12f,%.12f,%.12f", p.x(), p.y(), p.z());
  const test::CliResult i = Cli({"kin", "--ik", arg});
  ASSERT_EQ(i.code, kExitOk) << i.err;
  EXPECT_LT((FirstLine(i.out) - Eigen::Vector3d(0.2, 0.5, 0.3)).norm(), 1e-8);
}

TEST(CliTest, KinOutsideWorkspaceIsAClearError) {
  test::CliResult r = Cli({"kin", "--ik", "0,0,-0.5"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err.rfind("error: deltabench kin --ik 0,0,-0.5: outside the workspace: ", 0), 0u)
      << r.err;
  EXPECT_EQ(r.out, "");
  r = Cli({"kin", "--fk", "1,2"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "error: deltabench kin --fk '1,2': expected three comma-separated numbers\n");
  r = Cli({"kin"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err,
            "error: deltabench kin: give exactly one of --fk, --ik or --workspace (see deltabench "
            "kin --help)\n");
}

// --workspace: the table of the lateral reach against height, the widest height, and the
// margin at a point as the inverse kinematics gives it (the rest pose: q = 0.3497 rad, 0.9497
// rad from q_min = -0.6 over a range of 2 rad).
TEST(CliTest, KinWorkspacePrintsTheReachAndTheMarginAtAPoint) {
  test::CliResult r = Cli({"kin", "--workspace", "--at", "0,0,-0.117"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("z_m radius_m radius_reserve_m axis_reserve\n"), std::string::npos);
  EXPECT_NE(r.out.find("# widest with 15 % reserve: radius 0.069"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("joint-limit margin 0.9497 rad = 47.5 % of the range"), std::string::npos)
      << r.out;
  r = Cli({"kin", "--workspace", "--reserve", "0.6"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("--reserve 0.6: expected a fraction of the joint range in [0, 0.5)"),
            std::string::npos)
      << r.err;
  r = Cli({"kin", "--fk", "0.35,0.35,0.35", "--at", "0,0,-0.1"});
  EXPECT_EQ(r.code, kExitBadInput);
}

TEST(CliTest, KinUsesTheConfiguredGeometry) {
  const test::CliResult a = Cli({"kin", "--fk", "0.35,0.35,0.35"});
  const test::CliResult b = Cli({"kin", "--fk", "0.35,0.35,0.35", "--set", "arm.lower_arm=0.18"});
  ASSERT_EQ(b.code, kExitOk) << b.err;
  EXPECT_LT(FirstLine(b.out).z(), FirstLine(a.out).z() - 0.01);
}

TEST(CliTest, BinaryExitCodeIsTwoOnBadInput) {
  const std::string cmd = std::string(DELTABENCH_BINARY) +
                          " kin --fk 0.35,0.35,0.35 --set quad.mass=-3 >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
}  // namespace deltabench::bench
