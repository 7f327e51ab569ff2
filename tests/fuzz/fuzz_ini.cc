// libFuzzer target: a scenario file as the INI reader and the scenario loader take it
// (ReadIni, then every entry applied and the scenario validated: what `run CONFIG` does).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "bench/scenario/scenario.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

std::string ScratchFile() {
  char path[] = "/tmp/deltabench_fuzz_ini_XXXXXX";
  const int fd = ::mkstemp(path);
  if (fd >= 0) ::close(fd);
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = ScratchFile();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  deltabench::fuzz::ExpectInputErrorOnly([&] { (void)deltabench::bench::LoadScenario(path, {}); });
  return 0;
}
