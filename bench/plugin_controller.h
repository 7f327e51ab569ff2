#pragma once

// Controllers under test compiled separately: a shared library written against the C ABI
// of control/plugin_abi.h, loaded at run time (`--controller-plugin PATH`,
// `controller.plugin = PATH` with `controller.name = plugin`). docs/controllers.md has the
// guide.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bench/scenario_config.h"
#include "control/controller.h"
#include "control/controller_factory.h"
#include "control/plugin_abi.h"

namespace deltabench::bench {

/// A loaded plug-in library: its entry points, checked at load. Loaded with RTLD_NODELETE,
/// so that the code stays mapped for the life of the process (instances may be created
/// and destroyed many times, one per episode).
struct PluginLibrary {
  std::string path;  ///< as given
  std::string name;  ///< dbc_name() when exported and non-empty, else the file stem
  std::uint32_t (*abi_version)() = nullptr;
  void* (*create)(const dbc_kv* config, std::size_t n, char* error,
                  std::size_t error_size) = nullptr;
  void (*reset)(void* controller) = nullptr;
  int (*update)(void* controller, const dbc_observation* observation,
                const dbc_reference* reference, dbc_command* command, char* error,
                std::size_t error_size) = nullptr;
  void (*destroy)(void* controller) = nullptr;
};

/// Loads the plug-in at `path` and checks it: the file exists and loads, it exports
/// dbc_abi_version, dbc_create, dbc_reset, dbc_update and dbc_destroy, and its ABI version
/// is DELTABENCH_CONTROLLER_ABI_VERSION. Throws InputError naming `origin` (the key or
/// option that gave the path), the file, and the missing symbol or the version found and
/// expected.
std::shared_ptr<const PluginLibrary> LoadPluginLibrary(
    const std::string& path, const std::string& origin = "controller.plugin");

/// Thrown by PluginController::Update when the plug-in's dbc_update returns non-zero (or
/// throws across the ABI); the episode ends with status controller_error and this reason.
class PluginFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// control::Controller adapter around one instance of a plug-in.
class PluginController : public control::Controller {
 public:
  /// dbc_create with `config` (key/value text). Throws InputError when it returns NULL
  /// (with the plug-in's message).
  PluginController(std::shared_ptr<const PluginLibrary> library,
                   const std::vector<std::pair<std::string, std::string>>& config);
  ~PluginController() override;
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;

  void Reset() override;
  /// Throws PluginFailure when dbc_update fails; a non-finite command is returned as is
  /// (the episode ends with status non_finite).
  control::Command Update(const control::Observation& observation,
                          const control::Reference& reference) override;
  [[nodiscard]] std::string name() const override { return library_->name; }

 private:
  std::shared_ptr<const PluginLibrary> library_;
  void* handle_{nullptr};
};

/// The controller an episode flies: the built-in `name` (control::MakeController), or, for
/// "plugin", an instance of config.controller_plugin with config.plugin_config. Throws
/// InputError for a bad configuration or plug-in.
std::unique_ptr<control::Controller> MakeScenarioController(
    const ScenarioConfig& config, const std::string& name,
    const control::ControllerConfig& controller_config);

/// The checks of the controller keys at load: reference_method.* ranges that depend on
/// other keys, controller.name = plugin with a plug-in that loads and accepts the [plugin]
/// keys (one instance is created and destroyed), no [plugin] keys without a plug-in.
/// Throws InputError naming the key.
void ValidateControllerKeys(const ScenarioConfig& config);

/// The name of the controller under test for outputs: config.controller, or for "plugin"
/// the plug-in's dbc_name() (else its file stem).
std::string ControllerDisplayName(const ScenarioConfig& config);

}  // namespace deltabench::bench
