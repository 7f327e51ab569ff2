#include "bench/outputs.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "bench/errors.h"
#include "bench/events.h"
#include "bench/params.h"
#include "bench/plugin_controller.h"
#include "bench/version.h"
#include "physics/aerial_manipulator.h"

namespace deltabench::bench {

namespace fs = std::filesystem;

nlohmann::ordered_json Manifest(const ScenarioConfig& config, const std::string& config_path,
                                const std::vector<std::string>& command_line) {
  nlohmann::ordered_json j;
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

nlohmann::ordered_json ResultJson(const EpisodeResult& result) {
  nlohmann::ordered_json j;
  j["seed"] = result.seed;
  j["status"] = StatusName(result.status);
  j["reason"] = result.reason;
  nlohmann::ordered_json m;
  for (const auto& [name, value] : MetricList(result.metrics)) m[name] = value;
  j["metrics"] = m;
  return j;
}

void PrepareOutputDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError("--out " + dir + ": cannot create the output directory (" +
                     (ec ? ec.message() : std::string("not a directory")) + ")");
  }
  if (access(dir.c_str(), W_OK) != 0) {
    throw InputError("--out " + dir + ": the output directory is not writable");
  }
}

std::string ReadFileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
}

}  // namespace deltabench::bench
