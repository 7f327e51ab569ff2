#include "bench/scenario/scenario_params.h"

#include "bench/scenario/param_types.h"

namespace deltabench::bench {
namespace {

// the episode's own keys (the limits and telemetry rate: RegisterFlightParams)
void RegisterEpisode(ParamTable* t) {
  t->Add(keys::Number("episode.duration", [](auto& c) -> auto& { return c.episode.duration; },
                      Range{0.001, 86400.0}, "s", "simulated duration of one episode"));
  t->Add(keys::Uint64("episode.seed", [](auto& c) -> auto& { return c.episode.seed; },
                      "episode seed (wind, sensor noise and parameter draws derive from it)"));
  t->Add(keys::Text("episode.name", [](auto& c) -> auto& { return c.episode.name; },
                    "scenario name used in outputs"));
  t->Add(keys::Choice<StartMode>(
      "episode.start", [](auto& c) -> auto& { return c.episode.start; },
      {{"trimmed", StartMode::kTrimmed}, {"still_air", StartMode::kStillAir}},
      "trimmed: the vehicle starts at the trim for the mean wind at world.initial_position "
      "(attitude, rotor speeds), the estimator and the controller started there (a plug-in "
      "without dbc_trim starts cold); still_air: level still-air hover, controller and "
      "estimator cold (the old start: the mean wind arrives as a step)"));
}

// world.*, quad.*, arm.*, servo.*, aero.* and payload.*: the vehicle's own keys
void RegisterVehicle(ParamTable* t) {
  AddModuleKeys(t, physics::VehicleSpecs(), [](auto& c) -> auto& { return c.vehicle; });
}

void RegisterReferences(ParamTable* t) {
  AddModuleKeys(t, control::TrajectorySpecs("base_trajectory", "base (world frame)"),
                [](auto& c) -> auto& { return c.reference.base; });
  AddModuleKeys(t,
                control::TrajectorySpecs("effector_trajectory",
                                         "end-effector (frame given by effector_trajectory.frame)"),
                [](auto& c) -> auto& { return c.reference.effector; });
  using Frame = messages::Reference::EffectorFrame;
  t->Add(keys::Choice<Frame>("effector_trajectory.frame",
                             [](auto& c) -> auto& { return c.reference.effector_frame; },
                             {{"arm", Frame::kArm}, {"world", Frame::kWorld}},
                             "frame of the end-effector reference: arm (frame A) or world"));
}

}  // namespace

void RegisterScenarioParams(ParamTable* table) {
  RegisterEpisode(table);
  RegisterVehicle(table);
  RegisterReferences(table);
  RegisterFlightParams(table);
  RegisterEstimatorParams(table);
  RegisterWindParams(table);
  table->AddAlias("controller", "controller.name");
}

}  // namespace deltabench::bench
