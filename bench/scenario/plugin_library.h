#pragma once

// Controllers under test compiled separately: a shared library written against the C ABI
// of control/plugin_abi.h, loaded at run time (`--controller-plugin PATH`,
// `controller.plugin = PATH` with `controller.name = plugin`). docs/controllers.md has the
// guide.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/scenario/scenario_config.h"
#include "control/plugin_abi.h"

namespace deltabench::bench {

struct ChildEnd;  // bench/io/child_process.h

/// A loaded plug-in library: its entry points, checked at load. Loaded with RTLD_NODELETE,
/// so that the code stays mapped for the life of the process (instances may be created
/// and destroyed many times, one per episode).
struct PluginLibrary {
  std::string path;  ///< as given
  std::string name;  ///< dbc_name() when exported and non-empty, else the file stem
  std::uint32_t abi{0};  ///< its DELTABENCH_CONTROLLER_ABI_VERSION (1 or 2)
  std::uint32_t (*abi_version)() = nullptr;
  void* (*create)(const dbc_kv* config, std::size_t n, char* error,
                  std::size_t error_size) = nullptr;
  void (*reset)(void* controller) = nullptr;
  int (*update)(void* controller, const dbc_observation* observation,
                const dbc_reference* reference, dbc_command* command, char* error,
                std::size_t error_size) = nullptr;
  void (*destroy)(void* controller) = nullptr;
  /// Optional: null when the plug-in does not export dbc_trim (it then starts cold).
  int (*trim)(void* controller, const dbc_trim_point* trim) = nullptr;
};

/// Loads the plug-in at `path` and checks it: the file exists and loads, it exports
/// dbc_abi_version, dbc_create, dbc_reset, dbc_update and dbc_destroy (dbc_name and dbc_trim
/// are optional), and its ABI version is 1 to DELTABENCH_CONTROLLER_ABI_VERSION. Throws InputError naming `origin` (the key or
/// option that gave the path), the file, and the missing symbol or the version found and
/// expected.
std::shared_ptr<const PluginLibrary> LoadPluginLibrary(
    const std::string& path, const std::string& origin = "controller.plugin");

/// One instance of the plug-in: dbc_create with `config` (key/value text). Throws
/// InputError with the plug-in's message when it returns NULL (or throws across the ABI).
void* CreatePluginInstance(const PluginLibrary& library,
                           const std::vector<std::pair<std::string, std::string>>& config);

/// The checks of the controller keys at load: reference_method.* ranges that depend on
/// other keys, controller.name = plugin with a plug-in that loads and accepts the [plugin]
/// keys (one instance is created and destroyed, through CheckPlugin: in a child process),
/// no [plugin] keys without a plug-in.
/// Throws InputError naming the key.
void ValidateControllerKeys(const ScenarioConfig& config);

/// Checks config.controller_plugin as ValidateControllerKeys does (it loads, exports the
/// ABI, accepts the [plugin] keys) and returns its name (dbc_name() when exported and
/// non-empty, else the file stem). The plug-in's code runs in a child process
/// (bench/io/child_process.h), unless this process is itself a disposable one (a batch
/// worker, the episode's process of `run`); the answer is kept for the life of the process.
/// Throws InputError for a plug-in that is bad input (the message of LoadPluginLibrary or
/// CreatePluginInstance), std::runtime_error naming the plug-in and how its process ended
/// when it crashed, exited or ran past the load time limit while loading.
std::string CheckPlugin(const ScenarioConfig& config);

/// The time limit of CheckPlugin's child and of every other process that checks a
/// plug-in's code before the episodes fly (CheckEpisode) [s] (default 60; `run` and
/// `batch` set it from --episode-timeout when given).
void SetPluginLoadTimeLimit(double seconds);
double PluginLoadTimeLimit();

/// The std::runtime_error of a process that ran plug-in code to check it (`what`: "the
/// process loading it (...)") and ended without an answer: it names the plug-in and how
/// the process ended.
[[noreturn]] void ThrowPluginProcessLost(const std::string& plugin, const std::string& what,
                                         const ChildEnd& end);

/// The working directory when it is made; Restore() (and the destructor) make it the
/// working directory again. Held around each call into a plug-in, whose chdir would
/// otherwise move every relative path of the bench (its outputs among them).
class WorkingDirectory {
 public:
  WorkingDirectory();
  ~WorkingDirectory();
  WorkingDirectory(const WorkingDirectory&) = delete;
  WorkingDirectory& operator=(const WorkingDirectory&) = delete;
  void Restore() const;

 private:
  int fd_{-1};
};

/// The name of the controller under test for outputs: config.controller, for "plugin" the
/// plug-in's name (CheckPlugin; its file stem when the check fails), for "external" the
/// supplied controller's name.
std::string ControllerDisplayName(const ScenarioConfig& config);

}  // namespace deltabench::bench
