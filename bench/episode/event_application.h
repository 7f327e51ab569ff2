#pragma once

#include <memory>
#include <string>

#include "bench/scenario/events.h"
#include "control/controller.h"
#include "control/controller_factory.h"
#include "physics/aerial_manipulator.h"
#include "physics/sensors.h"
#include "wind/episode_wind.h"

namespace deltabench::bench {

/// What a timed event acts on: the physics, the wind, the controller in the air and the
/// configuration it was built from (whose payload belief follows the belief events, so that
/// a `controller.switch` builds the new controller with the belief in force).
struct EventTargets {
  physics::AerialManipulator& sim;
  physics::SensorSuite& sensors;
  wind::EpisodeWind& wind;
  std::unique_ptr<control::Controller>& controller;
  control::ControllerConfig& controller_config;
};

/// Applies one event (bench/scenario/events.h has what each does). Throws InputError
/// "ORIGIN: event 'TEXT': REASON" when it does not fit the state: a release with nothing
/// attached, an attach while attached, a payload the physics rejects, a belief update the
/// controller cannot take, an unknown controller.
void ApplyEvent(const Event& event, const EventTargets& targets);

/// Throws that InputError for `event` with `why`.
[[noreturn]] void EventFail(const Event& event, const std::string& why);

}  // namespace deltabench::bench
