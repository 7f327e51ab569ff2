#include "bench/episode/external_controller.h"

#include <utility>

namespace deltabench::bench {

HeldCommandController::HeldCommandController(std::string name, std::shared_ptr<HeldCommand> held)
    : name_(std::move(name)), held_(std::move(held)) {}

void HeldCommandController::Reset() { held_->command = messages::Command{}; }

messages::Command HeldCommandController::Update(const messages::Observation& observation,
                                                const messages::Reference& reference) {
  held_->observation = observation;
  held_->reference = reference;
  ++held_->updates;
  return held_->command;
}

HeldCommandSource::HeldCommandSource(std::string name)
    : name_(std::move(name)), held_(std::make_shared<HeldCommand>()) {}

std::unique_ptr<control::Controller> HeldCommandSource::Make() const {
  return std::make_unique<HeldCommandController>(name_, held_);
}

}  // namespace deltabench::bench
