#include "bench/scenario/manifest.h"

#include <unistd.h>

#include "bench/io/atomic_file.h"
#include "bench/io/version.h"
#include "bench/scenario/events.h"
#include "bench/scenario/params.h"
#include "bench/scenario/plugin_library.h"
#include "physics/aerial_manipulator.h"

namespace deltabench::bench {

nlohmann::ordered_json Manifest(const ScenarioConfig& config, const std::string& config_path,
                                const std::vector<std::string>& command_line,
                                const std::string& kind) {
  nlohmann::ordered_json j;
  j["kind"] = kind;
  j["deltabench_version"] = Version();
  j["build_type"] = BuildType();
  const int bullet = physics::AerialManipulator::BulletVersion();
  j["bullet_version"] = std::to_string(bullet / 100) + "." + std::to_string(bullet % 100);
  j["bullet_precision"] = "double";
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  j["host"] = host;
  j["command_line"] = command_line;
  j["config_file"] = config_path;
  j["seed"] = config.episode.seed;
  j["controller"] = ControllerDisplayName(config);
  if (!config.controller_plugin.empty()) {
    nlohmann::ordered_json plugin;
    plugin["path"] = config.controller_plugin;
    plugin["contents"] = FileContentHash(config.controller_plugin);  // part of a batch's hash
    nlohmann::ordered_json keys = nlohmann::ordered_json::object();
    for (const auto& [key, value] : config.plugin_config) keys[key] = value;
    plugin["config"] = keys;  // the [plugin] section, as passed to dbc_create
    j["controller_plugin"] = plugin;
  }
  nlohmann::ordered_json keys = nlohmann::ordered_json::object();
  for (const auto& [key, value] : ParamTable::Scenario().Dump(config)) keys[key] = value;
  j["config"] = keys;
  // timed events in the order they apply: applied time (tick * dt), as written, origin
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const Event& e : ResolveEvents(config)) {
    nlohmann::ordered_json item;
    item["time"] = static_cast<double>(e.tick) * config.vehicle.world.dt;
    item["text"] = e.text;
    item["origin"] = e.origin;
    events.push_back(item);
  }
  j["events"] = events;
  return j;
}

}  // namespace deltabench::bench
