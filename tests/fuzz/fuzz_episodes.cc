// libFuzzer target: an episodes.csv as ReadEpisodeTable reads it (what merge, the studies'
// --resume and reproduce read back). Its contract: a table whose columns all have one
// value per row, or std::runtime_error for a malformed file; anything else (another
// exception, a crash, a sanitizer report) is a bug.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "bench/montecarlo/episode_table.h"

namespace {

std::string ScratchFile() {
  char path[] = "/tmp/deltabench_fuzz_episodes_XXXXXX";
  const int fd = ::mkstemp(path);
  if (fd >= 0) ::close(fd);
  return path;
}

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "%s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = ScratchFile();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  using deltabench::bench::EpisodeTable;
  try {
    const EpisodeTable t = deltabench::bench::ReadEpisodeTable(path);
    const std::size_t rows = t.index.size();
    if (t.seed.size() != rows || t.status.size() != rows || t.reason.size() != rows) {
      Fail("a column of the table has another length than the index");
    }
    if (t.metrics.size() != t.metric_names.size() || t.drawn.size() != t.drawn_keys.size()) {
      Fail("the table's columns do not match its names");
    }
    for (const auto& column : t.metrics) {
      if (column.size() != rows) Fail("a metric column has another length than the index");
    }
    for (const auto& column : t.drawn) {
      if (column.size() != rows) Fail("a drawn column has another length than the index");
    }
    for (const std::string& m : t.metric_names) {
      if (t.OkValues(m).size() != rows) Fail("OkValues has another length than the index");
    }
    (void)t.failures();
  } catch (const std::runtime_error&) {
    // the contract: a malformed file is reported as such
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a std::runtime_error: %s\n", e.what());
    std::abort();
  }
  return 0;
}
