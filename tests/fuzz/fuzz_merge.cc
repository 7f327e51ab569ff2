// libFuzzer target: one shard's manifest.json and episodes.csv as `merge` reads them
// (MergeShards: the manifest's batch fields, the rows' indices, seeds and cells). The
// input is the manifest, a NUL byte, then the episodes.csv (no NUL: the manifest alone).
// Its contract: a merge, or an InputError naming what is wrong; anything else (another
// exception, a crash, a sanitizer report, memory past libFuzzer's limit) is a bug.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "bench/montecarlo/shard.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

namespace fs = std::filesystem;

// in memory where there is a tmpfs (the merge syncs every file it writes)
std::string ScratchDir() {
  std::string path = fs::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
  path += "/deltabench_fuzz_merge_XXXXXX";
  if (::mkdtemp(path.data()) == nullptr) std::abort();
  return path;
}

void Write(const fs::path& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (!text.empty()) std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir = ScratchDir();
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const fs::path shard = dir / "shard";
  const fs::path out = dir / "out";
  fs::remove_all(out);
  fs::create_directories(shard);
  Write(shard / "manifest.json", input.substr(0, nul));
  if (nul == std::string::npos) {
    fs::remove(shard / "episodes.csv");
  } else {
    Write(shard / "episodes.csv", input.substr(nul + 1));
  }
  deltabench::fuzz::ExpectInputErrorOnly(
      [&] { (void)deltabench::bench::MergeShards({shard.string()}, out.string()); });
  return 0;
}
