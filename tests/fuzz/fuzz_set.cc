// libFuzzer target: a command-line override as `--set` takes it (ParseOverride, the key
// table or the [plugin] / [events] entries, then the scenario's checks).

#include <cstddef>
#include <cstdint>
#include <string>

#include "bench/scenario/scenario.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // an argument cannot hold a NUL byte: what a shell passes ends at the first one
  std::string text(reinterpret_cast<const char*>(data), size);
  text = text.substr(0, text.find('\0'));
  deltabench::fuzz::ExpectInputErrorOnly(
      [&] { (void)deltabench::bench::LoadScenario("", {text}); });
  return 0;
}
