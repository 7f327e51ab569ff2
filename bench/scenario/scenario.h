#pragma once

#include <string>
#include <vector>

#include "bench/scenario/ini.h"
#include "bench/scenario/scenario_config.h"

namespace deltabench::bench {

/// Loads a scenario: built-in defaults (the values of configs/vehicle.ini), then the file
/// at `path` (with its includes; empty path: defaults only), then each "key=value" of
/// `overrides` in order. Validates every value and the cross-field constraints.
/// Throws InputError naming file, line, key, value and what was expected.
ScenarioConfig LoadScenario(const std::string& path,
                            const std::vector<std::string>& overrides = {});

/// Applies one entry of a scenario file or one `--set` to `config`: a table key (checked
/// by its own parser), a `[plugin]` key (ApplyPluginEntry) or an `[events]` entry (an
/// event text; a later entry of the same name replaces the earlier one in place). Every
/// command that reads a scenario goes through it. Throws InputError naming origin, key,
/// value and what was expected.
void ApplyScenarioEntry(ScenarioConfig& config, const IniEntry& entry);

/// A `[plugin]` entry ("plugin.KEY", the controller plug-in's own keys, passed to it as
/// text): stores it in config.plugin_config (a later KEY replaces the value in place) and
/// returns true; returns false for any other key.
bool ApplyPluginEntry(ScenarioConfig& config, const IniEntry& entry);

/// Cross-field checks (bounds ordered, arm closes at its initial pose, payload physical).
/// Throws InputError naming the keys involved.
void ValidateScenario(const ScenarioConfig& config);

}  // namespace deltabench::bench
