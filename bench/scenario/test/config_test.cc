// Config loading: good files resolve to the documented defaults; bad files and bad
// overrides fail with exact messages (file, line, key, value, what was expected) and
// exit code 2.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/io/errors.h"
#include "bench/scenario/params.h"
#include "bench/scenario/scenario.h"
#include "bench/scenario/test/bad_configs.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

std::string WriteFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(testing::TempDir()) / "deltabench_config_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.lexically_normal().string();
}

std::string LoadError(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    (void)LoadScenario(path, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ConfigTest, VehicleFileEqualsBuiltInDefaults) {
  const ParamTable& table = ParamTable::Scenario();
  const auto defaults = table.Dump(ScenarioConfig{});
  const auto loaded = table.Dump(LoadScenario("configs/vehicle.ini"));
  ASSERT_EQ(defaults.size(), loaded.size());
  for (std::size_t i = 0; i < defaults.size(); ++i) {
    EXPECT_EQ(defaults[i], loaded[i]) << defaults[i].first;
  }
}

TEST(ConfigTest, OverridesApplyInOrderAndRoundTrip) {
  const ScenarioConfig c =
      LoadScenario("configs/vehicle.ini", {"payload.mass=0.3", "payload.mass=0.4", "quad.inertia=0.01,0.02,0.03"});
  EXPECT_DOUBLE_EQ(c.vehicle.payload.mass, 0.4);
  EXPECT_DOUBLE_EQ(c.vehicle.quad.inertia_diag.y(), 0.02);
  // every formatted value parses back to the same bits
  const ParamTable& table = ParamTable::Scenario();
  ScenarioConfig copy;
  for (const auto& [key, value] : table.Dump(c)) table.Apply(copy, {key, value, "test"});
  EXPECT_EQ(table.Dump(copy), table.Dump(c));
}

TEST(ConfigTest, AliasesResolveToTheirKeyAndNameItShort) {
  const ParamTable& table = ParamTable::Scenario();
  EXPECT_EQ(table.ResolveAlias("controller"), "controller.name");
  EXPECT_EQ(table.ResolveAlias("controller.name"), "controller.name");
  EXPECT_EQ(table.ResolveAlias("quad.mass"), "quad.mass");
  EXPECT_EQ(table.ShortName("controller.name"), "controller");
  EXPECT_EQ(table.ShortName("quad.mass"), "quad.mass");
  // an alias is no key of the table: a config file names the key itself
  EXPECT_EQ(table.Find("controller"), nullptr);

  ParamTable own;
  own.AddAlias("m", "quad.mass");
  EXPECT_EQ(own.ResolveAlias("m"), "quad.mass");
  EXPECT_EQ(own.ShortName("quad.mass"), "m");
  EXPECT_EQ(own.ShortName("controller.name"), "controller.name");
}

TEST(ConfigTest, IncludeIsReadFirstAndOverridden) {
  const std::string base = WriteFile("base.ini", "[payload]\nmass = 0.1\nradius = 0.03\n");
  const std::string top = WriteFile("top.ini", "include = base.ini\n[payload]\nmass = 0.2\n");
  const ScenarioConfig c = LoadScenario(top);
  EXPECT_DOUBLE_EQ(c.vehicle.payload.mass, 0.2);
  EXPECT_DOUBLE_EQ(c.vehicle.payload.radius, 0.03);
  (void)base;
}

class BadConfigTest : public testing::TestWithParam<BadCase> {};

TEST_P(BadConfigTest, FailsWithExactMessage) {
  const BadCase& c = GetParam();
  const std::string path = WriteFile(std::string(c.name) + ".ini", c.text);
  const std::string expected = BadCaseMessage(c, path);
  EXPECT_EQ(LoadError(path), expected);
  // the command line's exit code and message: Table/BadConfigCliTest (bench/cli/test)
}

INSTANTIATE_TEST_SUITE_P(Table, BadConfigTest, testing::ValuesIn(BadConfigCases()), BadCaseName);

TEST(ConfigTest, MissingFileIsAnError) {
  EXPECT_EQ(LoadError("configs/no_such_file.ini"),
            "configs/no_such_file.ini: cannot open config file");
}

TEST(ConfigTest, IncludeCycleIsAnError) {
  const std::string a = WriteFile("cycle_a.ini", "include = cycle_b.ini\n");
  WriteFile("cycle_b.ini", "include = cycle_a.ini\n");
  const std::string msg = LoadError(a);
  EXPECT_NE(msg.find("include cycle through 'cycle_a.ini'"), std::string::npos) << msg;
}

TEST(ConfigTest, DirectoryIsNotAConfigFile) {
  const std::string as_dir =
      fs::path(WriteFile("anchor.ini", "")).parent_path().string() + "/a_directory.ini.d";
  fs::create_directories(as_dir);
  EXPECT_EQ(LoadError(as_dir), as_dir + ": is a directory, not a config file");
  const std::string top = WriteFile("includes_a_directory.ini", "include = a_directory.ini.d\n");
  EXPECT_EQ(LoadError(top),
            top + ":1: included 'a_directory.ini.d' is a directory, not a config file");
}

TEST(ConfigTest, IncludeChainDeeperThan64FilesIsAnError) {
  // chain_0 includes chain_1 ... includes chain_N (a few thousand would overflow the stack)
  const auto chain = [](const std::string& tag, int files) {
    for (int i = 0; i + 1 < files; ++i) {
      WriteFile(tag + std::to_string(i) + ".ini",
                "include = " + tag + std::to_string(i + 1) + ".ini\n");
    }
    WriteFile(tag + std::to_string(files - 1) + ".ini", "[payload]\nmass = 0.25\n");
    return fs::path(WriteFile(tag + "0.ini", "include = " + tag + "1.ini\n")).string();
  };
  EXPECT_EQ(LoadScenario(chain("deep64_", 64)).vehicle.payload.mass, 0.25);
  const std::string msg = LoadError(chain("deep65_", 65));
  EXPECT_NE(msg.find(":1: include 'deep65_64.ini' nests deeper than 64 files"), std::string::npos)
      << msg;
}

TEST(ConfigTest, ControlBytesInAMessageAreShownEscaped) {
  const std::string path = WriteFile("nul_byte.ini", std::string("[quad]\nmass = 1\0x\n", 18));
  const std::string msg = LoadError(path);
  EXPECT_NE(msg.find("value '1\\0x'"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\0'), std::string::npos);
  EXPECT_EQ(PrintableText(std::string("a\0b\x1b[31mc\td\n", 12)), "a\\0b\\x1b[31mc\td\n");
}

// Keys and values are UTF-8 text, checked where they are read (a file's line, --set), with
// the bad bytes shown escaped; a FIFO as a config or an include is refused before it is read.
TEST(ConfigTest, TextThatIsNotUtf8AndFilesThatAreNotRegularAreErrors) {
  const std::string latin1 = WriteFile("latin1.ini", "[episode]\nname = caf\xe9\n");
  EXPECT_EQ(LoadError(latin1), latin1 +
                                   ":2: key 'episode.name' value 'caf\\xe9': expected UTF-8 "
                                   "text (every key and value is) (the byte \\xe9 at offset "
                                   "3 is not part of a UTF-8 character)");
  EXPECT_NE(
      LoadError("", {"episode.name=\xff"}).find("--set episode.name=\\xff: key 'episode.name'"),
      std::string::npos);
  EXPECT_NE(LoadError("", {"\xffname=1"}).find("key '\\xffname'"), std::string::npos);
  EXPECT_EQ(LoadError("", {"episode.name=caf\xc3\xa9"}), "(no error)");
  const std::string fifo =
      fs::path(WriteFile("anchor.ini", "")).parent_path().string() + "/config.fifo";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_EQ(LoadError(fifo), "'" + fifo + "' is not a regular file (a FIFO), not a config file");
  const std::string top = WriteFile("includes_a_fifo.ini", "include = config.fifo\n");
  EXPECT_EQ(LoadError(top), top + ":1: include '" + fs::path(top).parent_path().string() +
                                "/config.fifo' is not a regular file (a FIFO), not a config file");
}

TEST(ConfigTest, PayloadTooLightForAnInertiaNamesItsKey) {
  EXPECT_EQ(LoadError("", {"payload.mass=1e-320"}),
            "payload.mass = 1e-320 kg is too light to simulate: expected 0 (no payload) or at "
            "least 1e-06 kg");
  EXPECT_EQ(LoadScenario("", {"payload.mass=1e-6"}).vehicle.payload.mass, 1e-6);
}

TEST(ConfigTest, BadOverrideNamesTheOption) {
  EXPECT_EQ(LoadError("", {"quad.mas=1"}),
            "--set quad.mas=1: unknown key 'quad.mas' (did you mean 'quad.mass'?); `deltabench "
            "keys` lists every key");
  EXPECT_EQ(LoadError("", {"payload.mass=heavy"}),
            "--set payload.mass=heavy: key 'payload.mass' value 'heavy': expected a number in [0, "
            "10] [kg] (not a number)");
  EXPECT_EQ(LoadError("", {"payload.mass"}), "--set 'payload.mass': expected key=value");
}

}  // namespace
}  // namespace deltabench::bench
