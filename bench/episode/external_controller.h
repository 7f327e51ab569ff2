#pragma once

// Controllers under test whose commands come from outside the episode: the step API of the
// Python module (python/) sets a command, then runs one outer-loop period of physics ticks
// with it held, the shared rate loop and mixer below it as for every controller.

#include <cstdint>
#include <memory>
#include <string>

#include "bench/scenario/scenario_config.h"
#include "control/controller.h"
#include "messages/command.h"
#include "messages/observation.h"
#include "messages/reference.h"

namespace deltabench::bench {

/// The command an external caller sets between two control ticks, and what the controller
/// was last shown (the inputs of its last Update).
struct HeldCommand {
  messages::Command command;  ///< returned by every Update until it is set again (zero at first)
  messages::Observation observation;  ///< the last Update's inputs
  messages::Reference reference;
  std::int64_t updates{0};  ///< Update calls so far
};

/// A controller whose Update returns the held command (the inputs are kept, not used).
/// Reset zeroes the command.
class HeldCommandController : public control::Controller {
 public:
  HeldCommandController(std::string name, std::shared_ptr<HeldCommand> held);
  void Reset() override;
  messages::Command Update(const messages::Observation& observation,
                           const messages::Reference& reference) override;
  [[nodiscard]] std::string name() const override { return name_; }

 private:
  std::string name_;
  std::shared_ptr<HeldCommand> held_;
};

/// The source of HeldCommandControllers that share one HeldCommand: set
/// config.controller = "external" and config.external_controller to it, and each episode of
/// the configuration flies the commands set in `held()`.
class HeldCommandSource : public ExternalControllerSource {
 public:
  explicit HeldCommandSource(std::string name = "external");
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] std::unique_ptr<control::Controller> Make() const override;
  [[nodiscard]] HeldCommand& held() const { return *held_; }

 private:
  std::string name_;
  std::shared_ptr<HeldCommand> held_;
};

}  // namespace deltabench::bench
