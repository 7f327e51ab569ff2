#include "bench/scenario/scenario.h"

#include <stdexcept>

#include "bench/io/errors.h"
#include "bench/scenario/events.h"
#include "bench/scenario/ini.h"
#include "bench/scenario/params.h"
#include "bench/scenario/plugin_library.h"
#include "control/trajectory.h"
#include "physics/config_validation.h"

namespace deltabench::bench {

bool ApplyPluginEntry(ScenarioConfig& config, const IniEntry& entry) {
  const std::string prefix = "plugin.";
  if (entry.key.rfind(prefix, 0) != 0 || entry.key.size() == prefix.size()) return false;
  const std::string key = entry.key.substr(prefix.size());
  for (auto& [k, v] : config.plugin_config) {
    if (k == key) {
      v = entry.value;
      return true;
    }
  }
  config.plugin_config.emplace_back(key, entry.value);
  return true;
}

void ApplyScenarioEntry(ScenarioConfig& config, const IniEntry& e) {
  if (ApplyPluginEntry(config, e)) return;
  // `[events]` keys are event texts (bench/events.h); a later entry of the same name
  // (an including file, --set events.NAME=...) replaces the earlier one in place
  const std::string prefix = "events.";
  if (e.key.rfind(prefix, 0) != 0 || e.key.size() == prefix.size()) {
    ParamTable::Scenario().Apply(config, e);
    return;
  }
  const EventEntry entry{e.key.substr(prefix.size()), e.value, e.origin};
  for (EventEntry& old : config.events) {
    if (old.name == entry.name) {
      old = entry;
      return;
    }
  }
  config.events.push_back(entry);
}

ScenarioConfig LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  ScenarioConfig config;
  if (!path.empty()) {
    for (const IniEntry& e : ReadIni(path)) ApplyScenarioEntry(config, e);
  }
  for (const std::string& o : overrides) ApplyScenarioEntry(config, ParseOverride(o));
  ValidateScenario(config);
  return config;
}

void ValidateScenario(const ScenarioConfig& config) {
  // each module checks its own keys (their ranges are in its lists) and what no single key
  // says; the message names the keys
  const auto module = [](const auto& check, const std::string& note = "") {
    try {
      check();
    } catch (const params::BadValue& e) {
      throw InputError(e.what() + note, e.key(), e.value(), e.expected());
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what() + note);
    }
  };
  module([&config] { physics::ValidateVehicleConfig(config.vehicle); });
  module([&config] {
    control::ValidateTrajectoryConfig(config.reference.base, "base_trajectory");
    control::ValidateTrajectoryConfig(config.reference.effector, "effector_trajectory");
  });
  module([&config] { wind::Validate(ResolveWindConfig(config)); });
  module([&config] { estimator::Validate(ResolveEstimatorConfig(config)); },
         " (unset, estimator.pose_latency is mocap.latency and the noises are the sensors')");
  (void)ResolveEvents(config);  // the [events] section: syntax and sequence
  ValidateControllerKeys(config);  // controller.*, px4.*, reference_method.*, [plugin]
}

}  // namespace deltabench::bench
