#include "bench/scenario/events.h"

#include "common/enum_names.h"
#include "common/utf8.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/scenario/param_types.h"
#include "bench/scenario/params.h"
#include "control/controller_factory.h"
#include "physics/aerial_manipulator.h"

namespace deltabench::bench {
namespace {

// the range of an event argument: that of the key it stands for (one range per quantity)
const Range& KeyRange(const std::string& key) {
  const Param* p = ParamTable::Scenario().Find(key);
  return *p->range;
}

std::vector<std::string> Tokens(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  std::string token;
  while (in >> token) out.push_back(token);
  return out;
}

std::string Join(const std::vector<std::string>& tokens, std::size_t first) {
  std::string out;
  for (std::size_t i = first; i < tokens.size(); ++i) out += (out.empty() ? "" : " ") + tokens[i];
  return out;
}

class EventParser {
 public:
  EventParser(const std::string& text, const std::string& origin, const ScenarioConfig& config)
      : config_(config) {
    tokens_ = Tokens(text);
    event_.origin = origin;
    event_.text = Join(tokens_, 0);
  }

  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError(event_.origin + ": event '" + EscapeInvalidUtf8(event_.text) + "': " + why);
  }

  Event Parse() {
    // every event is recorded in the manifest (JSON) and the telemetry: UTF-8 text only
    if (!IsValidUtf8(event_.text)) Fail("expected UTF-8 text (" + Utf8Problem(event_.text) + ")");
    if (tokens_.size() < 2) Fail("expected 'T NAME [key=value ...]' (T in s)");
    event_.body = Join(tokens_, 1);
    try {
      event_.time = ParseNumber(tokens_[0]);
    } catch (const std::invalid_argument&) {
      Fail("time '" + tokens_[0] + "' is not a number");
    }
    if (!std::isfinite(event_.time)) Fail("time '" + tokens_[0] + "' is not a finite number");
    if (event_.time < 0.0) Fail("negative time " + tokens_[0] + " s");
    // past any episode (episode.duration <= 86400 s), and its tick would not fit an integer
    if (event_.time > 1e9) Fail("time " + tokens_[0] + " s is after the end of any episode");
    event_.tick = EventTick(event_.time, config_.vehicle.world.dt);

    std::string name = tokens_[1];
    const auto eq = name.find('=');
    if (eq != std::string::npos) {
      inline_value_ = name.substr(eq + 1);
      has_inline_ = true;
      name = name.substr(0, eq);
    }
    for (std::size_t i = 2; i < tokens_.size(); ++i) {
      const std::string& t = tokens_[i];
      const auto e = t.find('=');
      if (e == std::string::npos) {
        positional_.push_back(t);
        continue;
      }
      const std::string key = t.substr(0, e);
      if (key.empty()) Fail("argument '" + t + "' has no key");
      for (const auto& [k, v] : args_) {
        if (k == key) Fail("argument '" + key + "' given twice");
      }
      args_.emplace_back(key, t.substr(e + 1));
    }

    if (name == "payload.release") {
      event_.kind = EventKind::kPayloadRelease;
      Only({"belief"}, 0, false);
      event_.update_belief = Belief();
    } else if (name == "payload.attach") {
      ParseAttach();
    } else if (name == "payload.belief") {
      event_.kind = EventKind::kPayloadBelief;
      Only({"mass"}, 0, false);
      event_.value = Number("mass", Required("mass"), KeyRange("belief.payload_mass"));
    } else if (name == "wind.speed" || name == "wind.mean_speed") {
      // wind.mean_speed: the earlier name, read as wind.speed (and recorded so)
      event_.kind = EventKind::kWindMeanSpeed;
      Only({}, 0, true);
      event_.value = Number("wind.speed", inline_value_, KeyRange("wind.speed"));
      event_.body = "wind.speed=" + inline_value_;
    } else if (name == "wind.direction") {
      event_.kind = EventKind::kWindDirection;
      Only({}, 0, true);
      event_.value = Number(name, inline_value_, KeyRange("wind.direction"));
    } else if (name == "wind.gust") {
      ParseGust();
    } else if (name == "mocap.dropout") {
      event_.kind = EventKind::kMocapDropout;
      Only({"duration"}, 0, false);
      event_.value = Number("duration", Required("duration"), KeyRange("episode.duration"));
    } else if (name == "controller.switch") {
      event_.kind = EventKind::kControllerSwitch;
      Only({}, 1, false);
      event_.controller = positional_[0];
      const std::vector<std::string> names = control::ControllerNames();
      if (std::find(names.begin(), names.end(), event_.controller) == names.end()) {
        std::string list;
        for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
        Fail("unknown controller '" + event_.controller + "' (expected one of: " + list + ")");
      }
    } else {
      Fail("unknown event '" + name +
           "' (expected payload.release, payload.attach, payload.belief, wind.speed=V, "
           "wind.direction=DEG, wind.gust, mocap.dropout or controller.switch NAME)");
    }
    return event_;
  }

 private:
  // allows only the keys `keys`, exactly `positional` bare arguments and an inline value
  // ("name=value") iff `inline_value`
  void Only(const std::vector<std::string>& keys, std::size_t positional, bool inline_value) {
    const std::string name = tokens_[1].substr(0, tokens_[1].find('='));
    if (inline_value && !has_inline_) Fail("expected " + name + "=VALUE");
    if (!inline_value && has_inline_) Fail("'" + name + "' takes no '=' value");
    if (positional_.size() != positional) {
      if (positional == 0)
        Fail("unexpected argument '" + positional_[0] + "' (expected key=value)");
      Fail("expected " + std::to_string(positional) + " name argument(s), got " +
           std::to_string(positional_.size()));
    }
    for (const auto& [k, v] : args_) {
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
        std::string list;
        for (const std::string& n : keys) list += (list.empty() ? "" : ", ") + n;
        Fail("unknown argument '" + k + "'" +
             (list.empty() ? std::string(" (" + name + " takes none)")
                           : " (expected " + list + ")"));
      }
    }
  }

  [[nodiscard]] const std::string* Find(const std::string& key) const {
    for (const auto& [k, v] : args_) {
      if (k == key) return &v;
    }
    return nullptr;
  }

  std::string Required(const std::string& key) const {
    const std::string* v = Find(key);
    if (v == nullptr) Fail("missing argument " + key + "=");
    return *v;
  }

  double Number(const std::string& key, const std::string& value, const Range& range) const {
    double v = 0.0;
    try {
      v = ParseNumber(value);
    } catch (const std::invalid_argument&) {
      Fail(key + " '" + value + "' is not a number");
    }
    if (!range.Contains(v)) Fail(key + " " + value + " is outside " + range.Text());
    return v;
  }

  bool Belief() const {
    const std::string* v = Find("belief");
    if (v == nullptr || *v == "keep") return false;
    if (*v == "update") return true;
    Fail("belief '" + *v + "': expected keep or update");
  }

  void ParseAttach() {
    event_.kind = EventKind::kPayloadAttach;
    static const std::vector<std::string> kKeys = {
        "mass",        "shape",           "radius",        "box_size",     "height",
        "inertia",     "com_offset",      "attachment",    "cable_anchor", "cable_length",
        "cable_model", "cable_stiffness", "cable_damping", "belief"};
    Only(kKeys, 0, false);
    event_.update_belief = Belief();
    ScenarioConfig scratch = config_;
    const ParamTable& table = ParamTable::Scenario();
    for (const auto& [k, v] : args_) {
      if (k == "belief") continue;
      const Param* p = table.Find("payload." + k);
      if (p == nullptr) Fail("unknown argument '" + k + "'");
      try {
        p->parse(scratch, v);
      } catch (const std::invalid_argument&) {
        Fail(k + " '" + v + "': expected " + p->expected +
             (p->unit.empty() ? "" : " [" + p->unit + "]"));
      }
    }
    event_.payload = scratch.vehicle.payload;
    if (!(event_.payload.mass > 0.0)) {
      Fail("the payload's mass must be > 0 kg (give mass=, the scenario's payload.mass is " +
           FormatDouble(event_.payload.mass) + ")");
    }
    try {
      physics::AerialManipulator::CheckPayload(event_.payload, config_.vehicle.world.dt);
    } catch (const std::invalid_argument& e) {
      Fail(e.what());
    }
  }

  void ParseGust() {
    event_.kind = EventKind::kWindGust;
    Only({"amplitude", "rise", "hold", "fall"}, 0, false);
    const std::string a = Required("amplitude");
    try {
      event_.gust.amplitude = ParseVec3(a);
    } catch (const std::invalid_argument&) {
      Fail("amplitude '" + a + "': expected x,y,z [m/s] (no spaces)");
    }
    // the ranges of the random gusts' amplitude and shape keys
    const Range& amplitude = KeyRange("wind.gust_amplitude_mean");
    for (int k = 0; k < 3; ++k) {
      if (!amplitude.Contains(event_.gust.amplitude(k))) {
        Fail("amplitude '" + a + "': each component must be in " + amplitude.Text() + " m/s");
      }
    }
    const auto duration = [&](const char* key, const char* range_key, double fallback) {
      const std::string* v = Find(key);
      return v == nullptr ? fallback : Number(key, *v, KeyRange(range_key));
    };
    event_.gust.rise = duration("rise", "wind.gust_rise_max", 1.0);
    event_.gust.hold = duration("hold", "wind.gust_hold_max", 0.0);
    event_.gust.fall = duration("fall", "wind.gust_fall_max", event_.gust.rise);
    event_.gust.start = static_cast<double>(event_.tick) * config_.vehicle.world.dt;
  }

  const ScenarioConfig& config_;
  std::vector<std::string> tokens_;
  Event event_;
  std::string inline_value_;
  bool has_inline_{false};
  std::vector<std::pair<std::string, std::string>> args_;
  std::vector<std::string> positional_;
};

}  // namespace

constexpr EnumNames<EventKind, 8> kEventKinds{{
    {EventKind::kPayloadRelease, "payload.release"},
    {EventKind::kPayloadAttach, "payload.attach"},
    {EventKind::kPayloadBelief, "payload.belief"},
    {EventKind::kWindMeanSpeed, "wind.speed"},
    {EventKind::kWindDirection, "wind.direction"},
    {EventKind::kWindGust, "wind.gust"},
    {EventKind::kControllerSwitch, "controller.switch"},
    {EventKind::kMocapDropout, "mocap.dropout"}}};

std::string EventKindName(EventKind kind) { return NameOf(kEventKinds, kind); }

std::int64_t EventTick(double time, double dt) {
  const double x = time / dt;
  return static_cast<std::int64_t>(std::ceil(x - 1e-9 * std::max(1.0, x)));
}

Event ParseEvent(const std::string& text, const std::string& origin, const ScenarioConfig& config) {
  return EventParser(text, origin, config).Parse();
}

std::vector<Event> ResolveEvents(const ScenarioConfig& config) {
  std::vector<Event> events;
  events.reserve(config.events.size());
  for (const EventEntry& e : config.events) {
    const std::string origin =
        e.origin.rfind("--event", 0) == 0 ? e.origin : e.origin + " [events] " + e.name;
    events.push_back(ParseEvent(e.text, origin, config));
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.tick < b.tick; });

  const double dt = config.vehicle.world.dt;
  const std::int64_t ticks = std::llround(config.episode.duration / dt);
  bool attached = config.vehicle.payload.mass > 0.0;
  for (const Event& e : events) {
    const auto fail = [&e](const std::string& why) {
      throw InputError(e.origin + ": event '" + e.text + "': " + why);
    };
    if (e.tick >= ticks) {
      fail("time " + FormatDouble(e.time) +
           " s is at or after the end of the episode "
           "(episode.duration = " +
           FormatDouble(config.episode.duration) + " s)");
    }
    const std::string at = " at t = " + FormatDouble(static_cast<double>(e.tick) * dt) + " s";
    if (e.kind == EventKind::kPayloadRelease) {
      if (!attached) fail("no payload is attached" + at + " (nothing to release)");
      attached = false;
    } else if (e.kind == EventKind::kPayloadAttach) {
      if (attached) fail("a payload is already attached" + at + " (release it first)");
      attached = true;
    }
  }
  return events;
}

std::string RecordedText(const Event& event, double dt) {
  // the shortest decimal that is k dt to round-off and reads back as tick k (1.501, not
  // 1.5010000000000001)
  const double t = static_cast<double>(event.tick) * dt;
  std::string time = FormatDouble(t);
  for (int digits = 1; digits < 17; ++digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, t);
    const double v = std::strtod(buf, nullptr);
    if (std::abs(v - t) <= 1e-12 * std::max(1.0, std::abs(t)) && EventTick(v, dt) == event.tick) {
      time = buf;
      break;
    }
  }
  return time + " " + event.body;
}

std::vector<EventEntry> ReadEventScript(const std::string& path, const std::string& option) {
  // a regular file only, read whole and capped: a FIFO or a device (`/dev/zero`) is refused
  // before it is read (bench/io/atomic_file.h)
  std::string text;
  try {
    text = ReadFileText(path, kMaxInputFileBytes);
  } catch (const std::runtime_error& e) {
    throw InputError(option + " '" + path + "': cannot be read (" + e.what() + ")");
  }
  std::vector<EventEntry> entries;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::size_t last = line.find_last_not_of(" \t\r");
    entries.push_back({"script " + std::to_string(n), line.substr(first, last - first + 1),
                       path + ":" + std::to_string(n)});
  }
  return entries;
}

}  // namespace deltabench::bench
