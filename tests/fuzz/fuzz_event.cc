// libFuzzer target: a timed event as `--event` and the [events] section take it
// (ParseEvent, then the sequence check ResolveEvents on the default scenario).

#include <cstddef>
#include <cstdint>
#include <string>

#include "bench/scenario/events.h"
#include "bench/scenario/scenario.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const deltabench::bench::ScenarioConfig defaults = deltabench::bench::LoadScenario("");
  const std::string text(reinterpret_cast<const char*>(data), size);
  deltabench::fuzz::ExpectInputErrorOnly(
      [&] { (void)deltabench::bench::ParseEvent(text, "--event", defaults); });
  deltabench::fuzz::ExpectInputErrorOnly([&] {
    deltabench::bench::ScenarioConfig config = defaults;
    config.events.push_back({"fuzz", text, "--event"});
    (void)deltabench::bench::ResolveEvents(config);
  });
  return 0;
}
