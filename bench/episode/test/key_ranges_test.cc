// One name and one range per parameter: every value a key's range accepts is accepted by
// the modules too, unless a check across keys rejects it, and then the message names the
// keys; every value outside the range is rejected with the key and the range that
// `deltabench keys` prints.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/io/errors.h"
#include "bench/scenario/params.h"
#include "bench/scenario/scenario.h"
#include "common/number_text.h"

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
      // a check across keys: it names the other key (a message naming only this key would be
      // a second range for it, written in a module)
      EXPECT_TRUE(NamesAnotherKey(error, p.key)) << set << ": " << error;
      EXPECT_EQ(error.find(" expected a number in"), std::string::npos)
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
