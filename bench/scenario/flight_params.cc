// Keys of the flight computer: the controller choice (the bench's) and its gains (control's
// own list), the controller's belief of the vehicle, the sensors (physics' own list), and
// the episode's termination bounds.

#include <cmath>

#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario_params.h"

namespace deltabench::bench {
namespace {

/// A number or the word "truth" (stored as NaN: the controller is told the true value).
template <typename F>
Param BeliefParam(std::string key, F field, double lo, double hi, std::string unit,
                  std::string help) {
  return params::OrWord(keys::Number(std::move(key), field, Range{lo, hi}, std::move(unit),
                                     std::move(help)),
                        "truth");
}

void RegisterController(ParamTable* t) {
  std::vector<std::string> names = control::ControllerNames();
  names.emplace_back("plugin");
  names.emplace_back("external");
  t->Add(keys::Names(
      "controller.name", [](auto& c) -> auto& { return c.controller; }, names,
      "controller under test: a built-in one, 'plugin' for the plug-in at controller.plugin, or "
      "'external' for one the embedding program supplies (a Python controller object)"));
  t->Add(keys::Text(
      "controller.plugin", [](auto& c) -> auto& { return c.controller_plugin; },
      "controller plug-in (.so, control/plugin_abi.h) flown when controller.name = plugin; "
      "its keys are the [plugin] section (docs/controllers.md)",
      /*allow_empty=*/true));
  // the flight computer's own keys: outer-loop rate, px4, the reference method, rate loop, arm
  AddModuleKeys(t, control::ControllerSpecs(), [](auto& c) -> auto& { return c.control; });
}

void RegisterBelief(ParamTable* t) {
  t->Add(BeliefParam("belief.mass", [](auto& c) -> auto& { return c.belief.mass; }, 0.01, 100.0,
                     "kg", "controller's belief of the vehicle mass without payload"));
  t->Add(BeliefParam("belief.payload_mass", [](auto& c) -> auto& { return c.belief.payload_mass; },
                     0.0, 10.0, "kg", "controller's belief of the payload mass"));
  t->Add(keys::Number("belief.inertia_scale",
                      [](auto& c) -> auto& { return c.belief.inertia_scale; }, Range{0.1, 10.0},
                      "", "believed inertia / true inertia"));
  t->Add(keys::Number("belief.k_f_scale", [](auto& c) -> auto& { return c.belief.k_f_scale; },
                      Range{0.1, 10.0}, "", "believed thrust coefficient / true"));
}

void RegisterSensors(ParamTable* t) {
  AddModuleKeys(t, physics::SensorSpecs(), [](auto& c) -> auto& { return c.sensors; });
}

void RegisterLimits(ParamTable* t) {
  t->Add(keys::Number("episode.settle_time",
                      [](auto& c) -> auto& { return c.episode.settle_time; }, Range{0.0, 1e5},
                      "s", "metrics start at this time"));
  t->Add(keys::Number("episode.telemetry_rate",
                      [](auto& c) -> auto& { return c.episode.telemetry_rate; }, Range{1e-3, 1e4},
                      "Hz", "telemetry CSV row rate (divides the physics rate)"));
  t->Add(keys::Number("episode.max_tilt", [](auto& c) -> auto& { return c.episode.max_tilt; },
                      Range{0.01, M_PI}, "rad", "tilt past which the episode ends as flipped"));
  t->Add(keys::Number("episode.max_position_error",
                      [](auto& c) -> auto& { return c.episode.max_position_error; },
                      Range{1e-3, 1e4}, "m", "base position error past which the episode ends"));
  t->Add(keys::Number("episode.max_speed", [](auto& c) -> auto& { return c.episode.max_speed; },
                      Range{0.1, 1e3}, "m/s",
                      "base speed past which the episode ends as diverged"));
}

}  // namespace

void RegisterFlightParams(ParamTable* table) {
  RegisterController(table);
  RegisterBelief(table);
  RegisterSensors(table);
  RegisterLimits(table);
}

}  // namespace deltabench::bench
