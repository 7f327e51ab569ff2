#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bench/scenario/scenario_config.h"
#include "payloads/payload.h"
#include "wind/wind_config.h"

namespace deltabench::bench {

/// What a timed event does.
enum class EventKind {
  kPayloadRelease,    ///< "payload.release [belief=update]"
  kPayloadAttach,     ///< "payload.attach [mass=..] [shape=..] ... [belief=update]"
  kPayloadBelief,     ///< "payload.belief mass=M"
  kWindMeanSpeed,     ///< "wind.speed=V" (also read as "wind.mean_speed=V")
  kWindDirection,     ///< "wind.direction=DEG"
  kWindGust,          ///< "wind.gust amplitude=x,y,z [rise=..] [hold=..] [fall=..]"
  kControllerSwitch,  ///< "controller.switch NAME"
  kMocapDropout,      ///< "mocap.dropout duration=D"
};

/// "payload.release", "payload.attach", ... (the event's name as written).
std::string EventKindName(EventKind kind);

/// One parsed timed event.
///
/// Syntax: "T NAME [ARG ...]", whitespace-separated, T the time [s] (a number >= 0), ARG
/// either `key=value` (no spaces inside a value; vectors as x,y,z) or, for
/// controller.switch, the controller's name. Names and arguments:
///   payload.release [belief=keep|update]
///       detach the attached payload; it falls on with its velocity. belief=update sets the
///       controller's payload belief to 0 kg; keep (the default) leaves it stale.
///   payload.attach [mass=] [shape=] [radius=] [box_size=] [height=] [inertia=]
///                  [com_offset=] [attachment=rigid|cable] [cable_anchor=] [cable_length=]
///                  [cable_model=rigid_link|spring_damper] [cable_stiffness=]
///                  [cable_damping=] [belief=keep|update]
///       attach a payload (physics::AerialManipulator::AttachPayload). Every field not
///       given is the scenario's [payload] value (same keys, ranges and units as
///       payload.*); the mass must end up > 0. belief=update tells the controller the new
///       mass; keep (the default) leaves its belief as it was.
///   payload.belief mass=M
///       the controller's belief of the payload mass becomes M kg (nothing physical).
///   wind.speed=V           mean wind speed [m/s, wind.speed's range] from now on (shear and
///                          direction stay); the earlier spelling wind.mean_speed=V is read
///                          and recorded as wind.speed=V
///   wind.direction=DEG     mean wind direction [deg, wind.direction convention] from now on
///   wind.gust amplitude=x,y,z [rise=R] [hold=H] [fall=F]
///       a 1 - cosine gust [m/s, world] starting at the event's tick; R default 1 s, H 0 s,
///       F default R.
///   mocap.dropout duration=D
///       the motion capture loses the vehicle for D s [episode.duration's range]: no frame
///       exposed from the event's tick until D later is delivered (the estimator coasts on
///       the IMU); the differenced velocity restarts after the gap.
///   controller.switch NAME
///       a new controller NAME built from the same configuration (with the payload belief
///       in force at that time); its state starts fresh (integrators, filters and the arm
///       controller reset), the shared rate loop and mixer keep theirs.
/// The turbulence keeps the intensities, axes and convection speed of the configured mean
/// wind whatever the wind events do. There is no generic `set key=value`: the running
/// physics, sensors and controller copy the configuration when they are built.
struct Event {
  double time{0.0};      ///< s, as written
  std::int64_t tick{0};  ///< physics tick the event applies at (EventTick)
  EventKind kind{EventKind::kPayloadRelease};
  std::string text;               ///< the event as written, whitespace runs collapsed to one space
  std::string body;               ///< `text` without its time: "NAME [ARG ...]"
  std::string origin;             ///< "configs/x.ini:12 [events] release" or "--event"
  payloads::PayloadSpec payload;  ///< kPayloadAttach: the spec to attach
  bool update_belief{false};      ///< kPayloadAttach / kPayloadRelease: belief=update
  /// kPayloadBelief: kg; kWindMeanSpeed: m/s; kWindDirection: deg; kMocapDropout: s
  double value{0.0};
  wind::ScheduledGust gust;  ///< kWindGust, start = tick * dt
  std::string controller;    ///< kControllerSwitch

  /// Whether applying it changes the controller's payload belief.
  [[nodiscard]] bool ChangesBelief() const {
    return kind == EventKind::kPayloadBelief || update_belief;
  }
};

/// The physics tick at whose start an event of time `time` [s] applies: the first tick k
/// with k dt >= time, i.e. k = ceil(time / dt - 1e-9) (the tolerance absorbs the
/// round-off of a time written as k dt, so that "T" printed from tick k reads back as k).
/// The event is applied after tick k - 1 has been stepped (state at time k dt) and before
/// the controller, rate loop and physics of tick k run.
std::int64_t EventTick(double time, double dt);

/// Parses one event of `config` (defaults for payload.attach come from config.vehicle.payload,
/// ticks from config.vehicle.world.dt). Throws InputError
/// "ORIGIN: event 'TEXT': REASON" for a syntax error, an unknown name or argument, a
/// negative time or a bad value.
Event ParseEvent(const std::string& text, const std::string& origin, const ScenarioConfig& config);

/// Every event of config.events, parsed and sorted by tick (ties in the given order), then
/// checked as a sequence by following the attach state from the configured payload
/// (payload.mass > 0: attached at t = 0): no release without an attached payload, no
/// attach while one is attached, no event at or after the end (tick >= duration / dt), and
/// every attached payload physical. Throws InputError naming the event and the reason.
std::vector<Event> ResolveEvents(const ScenarioConfig& config);

/// The event as written at its applied time: "T NAME ..." with T the shortest decimal
/// equal to tick * dt to round-off (1e-12 relative) that reads back as the same tick.
/// Replaying these texts (`--event`) applies every event at the same tick, so an
/// interactive session replays exactly.
std::string RecordedText(const Event& event, double dt);

/// Reads an event script: one event "T NAME [ARG ...]" per line, blank lines and lines
/// starting with '#' skipped (what the viewer's --save-events and falsify write). Returns
/// the events as entries {"script N", TEXT, "PATH:N"} to append to ScenarioConfig::events
/// (ResolveEvents then checks them, UTF-8 included). Only a regular file of at most
/// kMaxInputFileBytes is read (a FIFO or a device is refused before it is read). Throws
/// InputError "OPTION 'PATH': cannot be read (REASON)".
std::vector<EventEntry> ReadEventScript(const std::string& path, const std::string& option);

}  // namespace deltabench::bench
