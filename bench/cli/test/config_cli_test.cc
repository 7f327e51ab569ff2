// Bad config files through the command line: exit code 2, the exact message of loading the
// file (Table/BadConfigTest) on stderr, nothing on stdout.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bench/io/errors.h"
#include "bench/scenario/test/bad_configs.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

std::string WriteFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / "deltabench_config_cli_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.lexically_normal().string();
}

class BadConfigCliTest : public testing::TestWithParam<BadCase> {};

TEST_P(BadConfigCliTest, ExitsTwoWithTheMessageOnStderr) {
  const BadCase& c = GetParam();
  const std::string path = WriteFile(std::string(c.name) + ".ini", c.text);
  const std::string expected = BadCaseMessage(c, path);
  const test::CliResult r = test::Cli({"keys", path});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "error: " + expected + "\n");
  EXPECT_EQ(r.out, "");
}

INSTANTIATE_TEST_SUITE_P(Table, BadConfigCliTest, testing::ValuesIn(BadConfigCases()), BadCaseName);

}  // namespace
}  // namespace deltabench::bench
