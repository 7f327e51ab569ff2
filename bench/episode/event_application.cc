#include "bench/episode/event_application.h"

#include <exception>
#include <stdexcept>

#include "bench/io/errors.h"

namespace deltabench::bench {
namespace {

void SetBelief(const Event& e, const EventTargets& t, double mass) {
  t.controller_config.vehicle.payload_mass = mass;
  if (!t.controller->SetPayloadBelief(mass)) {
    EventFail(e, "controller '" + t.controller->name() + "' does not take payload belief updates");
  }
}

}  // namespace

void EventFail(const Event& e, const std::string& why) {
  throw InputError(e.origin + ": event '" + e.text + "': " + why);
}

void ApplyEvent(const Event& e, const EventTargets& t) {
  switch (e.kind) {
    case EventKind::kPayloadRelease:
      if (!t.sim.payload_attached()) EventFail(e, "no payload is attached (nothing to release)");
      t.sim.ReleasePayload();
      if (e.update_belief) SetBelief(e, t, 0.0);
      break;
    case EventKind::kPayloadAttach:
      if (t.sim.payload_attached()) EventFail(e, "a payload is already attached");
      try {
        t.sim.AttachPayload(e.payload);
      } catch (const std::exception& ex) {
        EventFail(e, ex.what());
      }
      if (e.update_belief) SetBelief(e, t, e.payload.mass);
      break;
    case EventKind::kPayloadBelief:
      SetBelief(e, t, e.value);
      break;
    case EventKind::kWindMeanSpeed:
      t.wind.SetMeanSpeed(e.value);
      break;
    case EventKind::kWindDirection:
      t.wind.SetMeanDirection(e.value);
      break;
    case EventKind::kWindGust:
      t.wind.AddGust(e.gust);
      break;
    case EventKind::kMocapDropout: {
      const double dt = t.sim.config().world.dt;
      t.sensors.DropMocap(e.tick, e.tick + std::llround(e.value / dt));
      break;
    }
    case EventKind::kControllerSwitch:
      try {
        t.controller = control::MakeController(e.controller, t.controller_config);
      } catch (const std::invalid_argument& ex) {
        EventFail(e, ex.what());
      }
      break;
  }
}

}  // namespace deltabench::bench
