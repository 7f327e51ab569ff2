// One name and one range per parameter: every key is declared once, by the module that owns
// the field it fills (or by the bench for the scenario's own fields), and the table reads
// that declaration; every value a key's range accepts is accepted by the modules too, unless
// a check across keys rejects it, and then the message names the keys; every value outside
// the range is rejected with the key and the range that `deltabench keys` prints.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/io/errors.h"
#include "bench/scenario/params.h"
#include "bench/scenario/scenario.h"
#include "common/number_text.h"
#include "control/controller_factory.h"
#include "control/trajectory.h"
#include "estimator/estimator_config.h"
#include "physics/sensors.h"
#include "physics/vehicle_config.h"
#include "wind/wind_config.h"

namespace deltabench::bench {
namespace {

// the message names at least one key of the table other than `except`
bool NamesAnotherKey(const std::string& message, const std::string& except) {
  for (const Param& p : ParamTable::Scenario().params()) {
    if (p.key == except) continue;
    std::size_t at = message.find(p.key);
    while (at != std::string::npos) {
      const std::size_t end = at + p.key.size();
      const bool word_end = end == message.size() ||
                            !(std::isalnum(static_cast<unsigned char>(message[end])) ||
                              message[end] == '_');
      if (word_end) return true;
      at = message.find(p.key, at + 1);
    }
  }
  return false;
}

// "v" for a number key, "v,v,v" for a vector key
std::string Value(const Param& p, double v) {
  const std::string s = FormatDouble(v);
  return p.scalar ? s : s + "," + s + "," + s;
}

// the error of loading `config` with key = value and checking an episode ("" when none)
std::string ErrorOf(const std::string& config, const std::string& set) {
  try {
    CheckEpisode(LoadScenario(config, {set}), /*telemetry=*/true);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// what a module's list says of one key: its range (or what it expects, for a key without
// one) and its unit
struct Declared {
  int lists{0};
  std::string range;
  std::string unit;
};

template <typename C>
void Declare(std::map<std::string, Declared>* out, const params::SpecList<C>& specs) {
  for (const params::Spec<C>& s : specs) {
    Declared& d = (*out)[s.key];
    ++d.lists;
    d.range = s.range ? s.range->Text() : s.expected;
    d.unit = s.unit;
  }
}

TEST(KeySpecs, EveryKeyHasExactlyOneSpec) {
  std::map<std::string, Declared> declared;
  Declare(&declared, physics::VehicleSpecs());
  Declare(&declared, physics::SensorSpecs());
  Declare(&declared, control::ControllerSpecs());
  Declare(&declared, control::TrajectorySpecs("base_trajectory", "base"));
  Declare(&declared, control::TrajectorySpecs("effector_trajectory", "end-effector"));
  Declare(&declared, estimator::SensorModelSpecs());
  Declare(&declared, estimator::FilterSpecs());
  Declare(&declared, wind::WindSpecs());
  // the scenario's own fields, declared by the bench (bench/scenario/*_params.cc)
  const std::set<std::string> bench_keys = {
      "episode.duration",       "episode.seed",          "episode.name",
      "episode.start",          "episode.settle_time",   "episode.telemetry_rate",
      "episode.max_tilt",       "episode.max_position_error", "episode.max_speed",
      "controller.name",        "controller.plugin",     "belief.mass",
      "belief.payload_mass",    "belief.inertia_scale",  "belief.k_f_scale",
      "estimator.type",         "wind.turbulence_model", "effector_trajectory.frame"};

  std::set<std::string> in_table;
  int from_modules = 0;
  for (const Param& p : ParamTable::Scenario().params()) {
    EXPECT_TRUE(in_table.insert(p.key).second) << p.key << " is twice in the table";
    const auto d = declared.find(p.key);
    if (d == declared.end()) {
      EXPECT_EQ(bench_keys.count(p.key), 1u) << p.key << " is declared by no module and is not "
                                             << "one of the scenario's own fields";
      continue;
    }
    ++from_modules;
    EXPECT_EQ(bench_keys.count(p.key), 0u) << p.key << " is declared by a module and the bench";
    EXPECT_EQ(d->second.lists, 1) << p.key << " is declared by " << d->second.lists << " lists";
    // the table reads the module's declaration: the same range (a choice may have a word
    // more, as wind.turbulence's "none") and unit
    const std::string& declared_range = d->second.range;
    const std::string core = declared_range.rfind("one of: ", 0) == 0
                                 ? declared_range.substr(std::string("one of: ").size())
                                 : declared_range;
    EXPECT_NE((p.range ? p.range->Text() : p.expected).find(core), std::string::npos) << p.key;
    EXPECT_EQ(p.unit, d->second.unit) << p.key;
  }
  for (const auto& [key, d] : declared) {
    EXPECT_EQ(in_table.count(key), 1u) << key << " is declared but not a key of the table";
  }
  for (const std::string& key : bench_keys) EXPECT_EQ(in_table.count(key), 1u) << key;
  std::cout << "[ measured ] " << in_table.size() << " keys: " << from_modules
            << " declared by the modules, " << in_table.size() - from_modules
            << " by the bench\n";
}

class KeyRanges : public testing::TestWithParam<const char*> {};

TEST_P(KeyRanges, EveryValueInsideARangeIsAcceptedOrRejectedNamingTheKeys) {
  int accepted = 0;
  int crossed = 0;
  for (const Param& p : ParamTable::Scenario().params()) {
    if (!p.range) continue;
    const Range& r = *p.range;
    const double inf = std::numeric_limits<double>::infinity();
    const double lo = r.lo_open ? std::nextafter(r.lo, inf) : r.lo;
    const double hi = r.hi_open ? std::nextafter(r.hi, -inf) : r.hi;
    for (const double v : {lo, hi}) {
      const std::string set = p.key + "=" + Value(p, v);
      const std::string error = ErrorOf(GetParam(), set);
      if (error.empty()) {
        ++accepted;
        continue;
      }
      ++crossed;
      // a check across keys: it names another key (a message calling this key's value out of
      // a range would be a second range for it, written in a module)
      EXPECT_TRUE(NamesAnotherKey(error, p.key)) << set << ": " << error;
      EXPECT_EQ(error.find("key '" + p.key + "' value"), std::string::npos)
          << set << " is inside " << r.Text() << " but was rejected as out of range: " << error;
    }
  }
  std::cout << "[ measured ] " << GetParam() << ": " << accepted << " bound values accepted, "
            << crossed << " rejected by a check across keys\n";
  EXPECT_GT(accepted, 2 * crossed);
}

TEST_P(KeyRanges, EveryValueOutsideARangeIsRejectedWithTheKeyAndTheRange) {
  for (const Param& p : ParamTable::Scenario().params()) {
    if (!p.range) continue;
    const Range& r = *p.range;
    const double inf = std::numeric_limits<double>::infinity();
    const double below = r.lo_open ? r.lo : std::nextafter(r.lo, -inf);
    const double above = r.hi_open ? r.hi : std::nextafter(r.hi, inf);
    for (const double v : {below, above}) {
      const std::string set = p.key + "=" + Value(p, v);
      const std::string error = ErrorOf(GetParam(), set);
      EXPECT_NE(error.find("key '" + p.key + "'"), std::string::npos) << set << ": " << error;
      EXPECT_NE(error.find(p.range->Text()), std::string::npos) << set << ": " << error;
      EXPECT_NE(error.find(p.expected), std::string::npos) << set << ": " << error;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, KeyRanges,
                         testing::Values("configs/vehicle.ini", "configs/hover_arm_payload.ini"),
                         [](const testing::TestParamInfo<const char*>& scenario) {
                           std::string name = scenario.param;
                           name = name.substr(name.find('/') + 1);
                           return name.substr(0, name.find('.'));
                         });

}  // namespace
}  // namespace deltabench::bench
