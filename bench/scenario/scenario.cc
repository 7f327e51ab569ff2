#include "bench/scenario/scenario.h"

#include <optional>
#include <stdexcept>

#include "bench/io/errors.h"
#include "bench/scenario/events.h"
#include "bench/scenario/ini.h"
#include "bench/scenario/params.h"
#include "bench/scenario/plugin_library.h"
#include "kinematics/delta_kinematics.h"
#include "payloads/payload.h"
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
  const physics::VehicleConfig& v = config.vehicle;
  if (!(v.quad.omega_min < v.quad.omega_max)) {
    throw InputError("quad.omega_min (" + FormatDouble(v.quad.omega_min) +
                     ") must be below quad.omega_max (" + FormatDouble(v.quad.omega_max) + ")");
  }
  if (v.arm.enabled) {
    const kinematics::DeltaGeometry& g = v.arm.geometry;
    if (!(g.q_min < g.q_max)) {
      throw InputError("arm.q_min (" + FormatDouble(g.q_min) + ") must be below arm.q_max (" +
                       FormatDouble(g.q_max) + ")");
    }
    std::optional<kinematics::DeltaKinematics> kin;
    try {
      kin.emplace(g);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());  // names the arm.* keys
    }
    try {
      (void)kin->Forward(v.arm.q_initial);
    } catch (const std::exception& e) {
      throw InputError(std::string("arm.q_initial: ") + e.what());
    }
  }
  try {
    control::ValidateTrajectoryConfig(config.reference.base, "base_trajectory");
    control::ValidateTrajectoryConfig(config.reference.effector, "effector_trajectory");
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  try {
    wind::Validate(ResolveWindConfig(config));
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  try {
    payloads::Validate(v.payload);
    physics::ValidateVehicleConfig(v);  // the physical checks (each names its keys)
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  try {
    estimator::Validate(ResolveEstimatorConfig(config));
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string(e.what()) +
                     " (unset, estimator.pose_latency is mocap.latency and the noises are the "
                     "sensors')");
  }
  (void)ResolveEvents(config);  // the [events] section: syntax and sequence
  ValidateControllerKeys(config);  // reference_method.*, controller.plugin and [plugin]
}

}  // namespace deltabench::bench
