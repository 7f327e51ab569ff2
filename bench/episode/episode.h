#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/episode/metrics.h"
#include "bench/scenario/events.h"
#include "bench/scenario/scenario_config.h"
#include "messages/observation.h"
#include "messages/reference.h"
#include "messages/state_estimate.h"
#include "messages/trim_point.h"
#include "physics/aerial_manipulator.h"
#include "physics/sensors.h"
#include "physics/trim.h"

namespace deltabench::bench {

/// An event as the episode applied it.
struct AppliedEvent {
  std::int64_t tick{0};  ///< physics tick it was applied at (before that tick ran)
  double t{0.0};         ///< s, tick * dt
  std::string text;      ///< RecordedText: "T NAME ..." with T = t; replays exactly
};

/// How an episode started (episode.start), for the manifest.
struct EpisodeStartRecord {
  StartMode mode{StartMode::kTrimmed};
  /// m/s, W: the mean wind (with its shear) at world.initial_position, the trim's wind
  Eigen::Vector3d mean_wind_W{Eigen::Vector3d::Zero()};
  physics::TrimSolution trim;  ///< the trim the vehicle starts at (trimmed only)
  /// The controller started at the trim (Controller::Trim / dbc_trim returned true).
  bool controller_trimmed{false};
  std::string controller_note;  ///< what the controller did with the trim, in words
  bool estimator_started{false};  ///< the estimator started at the trim state
};

/// The start record as JSON: mode, mean wind, the trim (attitude, thrust, rotor speeds,
/// aerodynamic force and moment, residuals) and what the controller and estimator did.
nlohmann::ordered_json StartJson(const EpisodeStartRecord& start);

struct EpisodeResult {
  std::uint64_t seed{0};
  EpisodeStatus status{EpisodeStatus::kOk};
  std::string reason;  ///< human-readable, empty when ok
  EpisodeMetrics metrics;
  std::vector<AppliedEvent> events;  ///< scripted and live, in the order applied
  EpisodeStartRecord start;          ///< how it started
};

/// One episode's result as JSON (status, reason, seed, metrics in SI units): `run`'s
/// summary.json.
nlohmann::ordered_json ResultJson(const EpisodeResult& result);

/// What an observer of the episode sees after each physics tick (for snapshots, the
/// viewer, tests). Valid only during the call.
struct TickView {
  const physics::AerialManipulator& sim;
  const messages::Reference& reference;  ///< the reference of the last control step
  const Eigen::Vector3d& p_WE_des;       ///< m, desired end-effector position, world
  const messages::StateEstimate& estimate;   ///< the flight computer's state estimate
  const physics::SensorSuite& sensors;       ///< the sensors (their true biases, for tests)
};

struct EpisodeOptions {
  /// CSV time series at episode.telemetry_rate ("" = none). Its last column, `event`, lists the
  /// events applied since the previous row (their RecordedText, joined with "; "; empty
  /// when none): a row at time t lists those applied at times in (t_previous_row, t].
  /// Written to its temporary (bench/io/atomic_file.h) while the episode flies; Finish()
  /// gives it its name, complete, unless keep_telemetry says otherwise. An episode that
  /// throws or is destroyed before Finish() leaves nothing under this name.
  std::string telemetry_path;
  /// Whether Finish() keeps the telemetry file of an episode that ended with this status
  /// (null: always); a dropped file leaves nothing behind.
  std::function<bool(EpisodeStatus)> keep_telemetry;
  /// Called after every physics tick (and once before the first) when set.
  std::function<void(const TickView&)> on_tick;
  /// Live events (the interactive viewer): called with tick k once the state at k dt is
  /// known (after on_tick of tick k - 1), before tick k runs; the events it appends (built
  /// with ParseEvent, their time is ignored) are applied at tick k after the scripted ones
  /// of that tick, exactly as `--event "RecordedText"` would apply them. A live event that
  /// does not fit the state (release with nothing attached, ...) throws InputError.
  std::function<void(std::int64_t tick, std::vector<Event>* events)> live_events;
  /// Build everything (world, sensors, controller, references, the telemetry rate when
  /// telemetry_path is set, the start at the trim) and return before the first tick,
  /// opening no file: every InputError the episode can raise, raised before a command
  /// writes anything.
  bool check_only{false};
};

/// One episode, stepped tick by tick: `run`, `batch`, `snapshot`, the viewer and the
/// benchmarks all fly through it (RunEpisode is its loop). The constructor builds a fresh
/// world, wind, sensors, controller and references from `config` (seed
/// config.episode.seed), applies the events of tick 0, writes the first telemetry row and
/// calls on_tick once; each Step() then runs one physics tick: the controller on its ticks,
/// the rate loop and mixer on theirs, the physics, the sensors, the termination checks, the
/// metrics, on_tick, the events of the next tick and the telemetry row when due.
class Episode {
 public:
  /// Throws InputError for a configuration the episode cannot be built from (as
  /// RunEpisode). With options.check_only it builds everything, opens no file and does not
  /// start: only the checks.
  Episode(const ScenarioConfig& config, EpisodeOptions options);
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  /// Runs the next physics tick. Returns false once the episode has ended (its duration
  /// reached or a termination bound hit); then it does nothing. Never throws for a failing
  /// flight; throws InputError for a live event that does not fit the state.
  bool Step();
  /// True once the episode has ended.
  [[nodiscard]] bool done() const;
  /// The physics tick the next Step() runs.
  [[nodiscard]] std::int64_t tick() const;
  /// Physics ticks per outer-loop (controller) period: the controller's Update runs on the
  /// ticks that are multiples of it.
  [[nodiscard]] std::int64_t control_period() const;
  /// When the next tick is a control tick: sets the observation and the reference that the
  /// controller's Update will get there (computed as Step computes them; the episode does
  /// not change) and returns true. Returns false, setting nothing, on other ticks and once
  /// the episode has ended. What an external controller that decides between two control
  /// ticks (the step API, bench/episode/external_controller.h) is shown.
  bool ControlInputs(messages::Observation* observation, messages::Reference* reference) const;
  /// The steady flight a trimmed start (episode.start = trimmed) begins in, what the
  /// episode's controller was given by Controller::Trim; null for a still-air start. An
  /// external controller that flies the episode from outside trims itself with it.
  [[nodiscard]] const messages::TrimPoint* trim_point() const;
  /// The state as an observer sees it (valid until the next Step()).
  [[nodiscard]] TickView view() const;
  /// How it started (the trim, whether the controller and the estimator took it).
  [[nodiscard]] const EpisodeStartRecord& start() const;
  /// The metrics so far and the status; gives the telemetry file its name (or drops it,
  /// options.keep_telemetry). Throws OutputError when the telemetry cannot be written.
  EpisodeResult Finish();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Runs one episode of `config` with seed config.episode.seed: builds a fresh world,
/// sensors, controller and references, flies for episode.duration or until a termination
/// bound, and returns the metrics. Never throws for a failing flight (that is a status);
/// throws InputError for a configuration the episode cannot be built from, including an
/// invalid event sequence (ResolveEvents) or a belief event for a controller that cannot
/// take belief updates — all checked before the first tick. Timed events (bench/events.h)
/// apply at the start of their tick; the controller's payload belief changes only through
/// them.
EpisodeResult RunEpisode(const ScenarioConfig& config, const EpisodeOptions& options = {});

/// Throws the InputError RunEpisode would throw for `config` (with a telemetry file when
/// `telemetry`), without flying or writing anything: for commands to call before they
/// create their outputs. Returns how the episode would start (the trim, whether the
/// controller takes it). With a controller plug-in, the episode is built in a child
/// process (bench/io/child_process.h) held to PluginLoadTimeLimit(), unless this process
/// is a disposable one: a crash, exit or hang of the plug-in's code there is a
/// std::runtime_error naming the plug-in and how that process ended.
EpisodeStartRecord CheckEpisode(const ScenarioConfig& config, bool telemetry);

/// The controller configuration the episode uses: config.control with the vehicle belief
/// filled from the truth and overridden by config.belief.
control::ControllerConfig ResolveControllerConfig(const ScenarioConfig& config);

}  // namespace deltabench::bench
