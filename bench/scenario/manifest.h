#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/scenario/scenario_config.h"

namespace deltabench::bench {

/// The manifest of an output directory: its kind (the command whose outputs it holds:
/// "run", "batch", "sensitivity", ...; bench/io/output_dir.h), version, build, Bullet
/// version, the command line, the config file, the seed and every resolved key (so the run
/// can be repeated).
nlohmann::ordered_json Manifest(const ScenarioConfig& config, const std::string& config_path,
                                const std::vector<std::string>& command_line,
                                const std::string& kind = "run");

}  // namespace deltabench::bench
