#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/episode.h"
#include "bench/scenario_config.h"

namespace deltabench::bench {

/// The manifest of an output directory: version, build, Bullet version, the command line,
/// the config file, the seed and every resolved key (so the run can be repeated).
nlohmann::ordered_json Manifest(const ScenarioConfig& config, const std::string& config_path,
                                const std::vector<std::string>& command_line);

/// One episode's result as JSON (status, reason, seed, metrics in SI units).
nlohmann::ordered_json ResultJson(const EpisodeResult& result);

/// Creates `dir` (and parents) and checks it is writable; throws InputError naming it.
void PrepareOutputDir(const std::string& dir);

/// The whole content of the file at `path`; throws std::runtime_error naming it when it
/// cannot be read.
std::string ReadFileText(const std::string& path);

/// Writes `text` to `path` atomically (a temporary file in the same directory, then a
/// rename), so that a reader never sees a half-written file.
void WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace deltabench::bench
