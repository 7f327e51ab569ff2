#pragma once

// The adapter that flies a controller plug-in (bench/scenario/plugin_library.h loads it)
// in an episode.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bench/scenario/plugin_library.h"
#include "bench/scenario/scenario_config.h"
#include "control/controller.h"
#include "control/controller_factory.h"
#include "messages/command.h"
#include "messages/observation.h"
#include "messages/reference.h"
#include "messages/trim_point.h"

namespace deltabench::bench {

/// Thrown by a controller's Update that failed in a way it reports itself (a plug-in's
/// non-zero return, a Python controller's exception); the episode ends with status
/// controller_error and this message as the reason.
class ControllerFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown by PluginController::Update when the plug-in's dbc_update returns non-zero (or
/// throws across the ABI); the episode ends with status controller_error and this reason.
class PluginFailure : public ControllerFailure {
 public:
  using ControllerFailure::ControllerFailure;
};

/// The ABI's structs (control/plugin_abi.h) of what a controller is given and returns: the
/// observation as a plug-in of ABI version `abi` sees it (version 1: the estimate left
/// zero), the reference, the command back, and the trim point of a trimmed start. What the plug-ins and the Python
/// controllers (python/) are shown.
dbc_observation AbiObservation(const messages::Observation& o, int abi);
dbc_reference AbiReference(const messages::Reference& r);
messages::Command CommandFromAbi(const dbc_command& cmd);
dbc_trim_point AbiTrimPoint(const messages::TrimPoint& trim);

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
  messages::Command Update(const messages::Observation& observation,
                           const messages::Reference& reference) override;
  [[nodiscard]] std::string name() const override { return library_->name; }
  /// dbc_trim when the plug-in exports it (true when it returned non-zero); false, the
  /// plug-in untouched, when it does not.
  bool Trim(const messages::TrimPoint& trim) override;
  /// What the last Trim did, in words (for the manifest).
  [[nodiscard]] const std::string& trim_note() const { return trim_note_; }

 private:
  std::shared_ptr<const PluginLibrary> library_;
  WorkingDirectory cwd_;  // put back after each call: the plug-in's chdir moves nothing
  void* handle_{nullptr};
  std::string trim_note_;
};

/// The controller an episode flies: the built-in `name` (control::MakeController), for
/// "plugin" an instance of config.controller_plugin with config.plugin_config, for
/// "external" one of config.external_controller. Throws InputError for a bad configuration
/// or plug-in, or "external" without a supplied controller.
std::unique_ptr<control::Controller> MakeScenarioController(
    const ScenarioConfig& config, const std::string& name,
    const control::ControllerConfig& controller_config);

}  // namespace deltabench::bench
