#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "bench/scenario/events.h"
#include "bench/scenario/scenario_config.h"
#include "physics/aerial_manipulator.h"

namespace deltabench::bench {

/// How an episode ended.
enum class EpisodeStatus {
  kOk,                ///< ran its full duration
  kNonFinite,         ///< the state or a command became NaN / infinite
  kFlipped,           ///< tilt past episode.max_tilt
  kGroundContact,     ///< the vehicle touched the ground
  kPositionBound,     ///< base error past episode.max_position_error
  kSpeedBound,        ///< base speed past episode.max_speed
  kServoSingularity,  ///< the linkage reached a singular configuration
  kControllerError,   ///< the controller threw or failed
};

/// "ok", "non_finite", "flipped", ... (stable names used in every output file).
std::string StatusName(EpisodeStatus status);

/// Per-episode metrics, from ground truth after episode.settle_time.
struct EpisodeMetrics {
  double base_rmse{0.0};        ///< m, RMS of |p_WB - p_ref|
  double base_max_error{0.0};   ///< m, max of |p_WB - p_ref|
  /// m, RMS of |p_WE - p_WE,des| in W; for an arm-frame reference p_WE,des is that reference
  /// placed at the actual base pose (the arm's tracking error), for a world-frame reference
  /// it is the reference itself (the error the base's motion adds included)
  double ee_rmse{0.0};
  double ee_std{0.0};           ///< m, standard deviation of |p_WE - p_WE,des|
  double ee_max_error{0.0};     ///< m
  double max_tilt{0.0};         ///< rad, largest base tilt
  double motor_saturation_time{0.0};  ///< s, time the mixer could not meet the demand
  double servo_saturation_time{0.0};  ///< s, time a servo command was at its velocity limit
  double closure_error_max{0.0};      ///< m, largest ball-joint gap of the linkage
  double duration{0.0};               ///< s, simulated time until the end
};

/// Names and values of the metrics, in a fixed order (for tables and CSV columns).
std::vector<std::pair<std::string, double>> MetricList(const EpisodeMetrics& metrics);

/// An event as the episode applied it.
struct AppliedEvent {
  std::int64_t tick{0};  ///< physics tick it was applied at (before that tick ran)
  double t{0.0};         ///< s, tick * dt
  std::string text;      ///< RecordedText: "T NAME ..." with T = t; replays exactly
};

struct EpisodeResult {
  std::uint64_t seed{0};
  EpisodeStatus status{EpisodeStatus::kOk};
  std::string reason;  ///< human-readable, empty when ok
  EpisodeMetrics metrics;
  std::vector<AppliedEvent> events;  ///< scripted and live, in the order applied
};

/// One episode's result as JSON (status, reason, seed, metrics in SI units): `run`'s
/// summary.json.
nlohmann::ordered_json ResultJson(const EpisodeResult& result);

/// What an observer of the episode sees after each physics tick (for snapshots, the
/// viewer, tests). Valid only during the call.
struct TickView {
  const physics::AerialManipulator& sim;
  const control::Reference& reference;   ///< the reference of the last control step
  const Eigen::Vector3d& p_WE_des;       ///< m, desired end-effector position, world
};

struct EpisodeOptions {
  /// CSV time series at episode.telemetry_rate ("" = none). Its last column, `event`, lists the
  /// events applied since the previous row (their RecordedText, joined with "; "; empty
  /// when none): a row at time t lists those applied at times in (t_previous_row, t].
  std::string telemetry_path;
  /// Called after every physics tick (and once before the first) when set.
  std::function<void(const TickView&)> on_tick;
  /// Live events (the interactive viewer): called with tick k once the state at k dt is
  /// known (after on_tick of tick k - 1), before tick k runs; the events it appends (built
  /// with ParseEvent, their time is ignored) are applied at tick k after the scripted ones
  /// of that tick, exactly as `--event "RecordedText"` would apply them. A live event that
  /// does not fit the state (release with nothing attached, ...) throws InputError.
  std::function<void(std::int64_t tick, std::vector<Event>* events)> live_events;
  /// Build everything (world, sensors, controller, references, the telemetry rate when
  /// telemetry_path is set) and return before the first tick, opening no file: every
  /// InputError the episode can raise, raised before a command writes anything.
  bool check_only{false};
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
/// create their outputs.
void CheckEpisode(const ScenarioConfig& config, bool telemetry);

/// The controller configuration the episode uses: config.control with the vehicle belief
/// filled from the truth and overridden by config.belief.
control::ControllerConfig ResolveControllerConfig(const ScenarioConfig& config);

}  // namespace deltabench::bench
