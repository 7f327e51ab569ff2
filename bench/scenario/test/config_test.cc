// Config loading: good files resolve to the documented defaults; bad files and bad
// overrides fail with exact messages (file, line, key, value, what was expected) and
// exit code 2.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/cli/cli.h"
#include "bench/io/errors.h"
#include "bench/scenario/params.h"
#include "bench/scenario/scenario.h"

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

struct BadCase {
  const char* name;
  const char* text;
  const char* message;  // "$F" stands for the file's path
};

class BadConfigTest : public testing::TestWithParam<BadCase> {};

TEST_P(BadConfigTest, FailsWithExactMessage) {
  const BadCase& c = GetParam();
  const std::string path = WriteFile(std::string(c.name) + ".ini", c.text);
  std::string expected = c.message;
  for (auto pos = expected.find("$F"); pos != std::string::npos; pos = expected.find("$F")) {
    expected.replace(pos, 2, path);
  }
  EXPECT_EQ(LoadError(path), expected);

  // the CLI turns it into exit code 2 with the message on stderr
  std::ostringstream out, err;
  EXPECT_EQ(RunCli({"keys", path}, out, err), kExitBadInput);
  EXPECT_EQ(err.str(), "error: " + expected + "\n");
  EXPECT_EQ(out.str(), "");
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadConfigTest,
    testing::Values(
        BadCase{"unknown_key", "[quad]\nmas = 1.0\n",
                "$F:2: unknown key 'quad.mas' (did you mean 'quad.mass'?); `deltabench keys` "
                "lists every key"},
        BadCase{"out_of_range", "# vehicle\n[quad]\nmass = -1\n",
                "$F:3: key 'quad.mass' value '-1': expected a number in [0.01, 100] [kg] (out of "
                "range)"},
        BadCase{"not_a_number", "[arm]\nupper_arm = 0.1m\n",
                "$F:2: key 'arm.upper_arm' value '0.1m': expected a number in [0.001, 2] [m] (not "
                "a number)"},
        BadCase{"short_vector", "[payload]\ncom_offset = 0,0\n",
                "$F:2: key 'payload.com_offset' value '0,0': expected three comma-separated "
                "numbers x,y,z, each in [-1, 1] [m] (need three comma-separated numbers)"},
        BadCase{"bad_choice", "[payload]\nshape = cone\n",
                "$F:2: key 'payload.shape' value 'cone': expected one of: sphere, box, cylinder, "
                "given (unknown choice)"},
        BadCase{"bad_bool", "[arm]\nenabled = maybe\n",
                "$F:2: key 'arm.enabled' value 'maybe': expected true or false (not a boolean)"},
        BadCase{"bad_integer", "[servo]\ncounts_per_turn = 4096.5\n",
                "$F:2: key 'servo.counts_per_turn' value '4096.5': expected an integer in [16, "
                "16777216] (not an integer)"},
        BadCase{"malformed_section", "[quad\nmass = 1\n",
                "$F:1: malformed section header '[quad' (expected [name])"},
        BadCase{"missing_equals", "[quad]\nmass 1.2\n",
                "$F:2: expected 'key = value', got 'mass 1.2'"},
        BadCase{"duplicate_key", "[quad]\nmass = 1.2\n\nmass = 1.3\n",
                "$F:4: key 'quad.mass' already set on line 2"},
        BadCase{"missing_include", "include = nowhere.ini\n",
                "$F:1: included file 'nowhere.ini' not found"},
        BadCase{"bounds_order", "[arm]\nq_min = 1.0\nq_max = 0.5\n",
                "arm.q_min (1) must be below arm.q_max (0.5)"},
        BadCase{"arm_does_not_close", "[arm]\nlower_arm = 0.01\n",
                "arm geometry: no arm can close: arm.lower_arm (0.01 m) is shorter than the "
                "smallest horizontal elbow-to-joint distance 0.0599967 m over [arm.q_min, "
                "arm.q_max]"}),
    [](const testing::TestParamInfo<BadCase>& p) { return std::string(p.param.name); });

TEST(ConfigTest, MissingFileIsAnError) {
  EXPECT_EQ(LoadError("configs/no_such_file.ini"), "configs/no_such_file.ini: cannot open config file");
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
