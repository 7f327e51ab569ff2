#include "bench/montecarlo/design.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include "bench/io/errors.h"
#include "common/constants.h"
#include "common/number_text.h"

namespace deltabench::bench {
namespace {

struct DisturbanceSpec {
  const char* key;
  double lo;
  double hi;
  bool lo_open;
  double fallback;
  const char* unit;
};

// the ranges of the event arguments they become (bench/scenario/events.cc checks them again
// on the event itself)
const DisturbanceSpec kDisturbances[] = {
    {"gust.amplitude", 0.0, 30.0, false, 3.0, "m/s"},
    {"gust.direction", -360.0, 360.0, false, 0.0, "deg"},
    {"gust.elevation", -90.0, 90.0, false, 0.0, "deg"},
    {"gust.time", 0.0, 1e6, false, 2.0, "s"},
    {"gust.rise", 0.0, 60.0, true, 1.0, "s"},
    {"gust.hold", 0.0, 60.0, false, 0.0, "s"},
    {"release.time", 0.0, 1e6, false, 0.0, "s"},
    {"dropout.time", 0.0, 1e6, false, 2.0, "s"},
    {"dropout.duration", 0.0, 60.0, true, 0.5, "s"},
};

const DisturbanceSpec* FindDisturbance(const std::string& key) {
  for (const DisturbanceSpec& d : kDisturbances) {
    if (key == d.key) return &d;
  }
  return nullptr;
}

std::string RangeText(const DisturbanceSpec& d) {
  return std::string(d.lo_open ? "(" : "[") + FormatShort(d.lo) + ", " + FormatShort(d.hi) + "] " +
         d.unit;
}

}  // namespace

const std::vector<std::string>& DesignKey::DisturbanceKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const DisturbanceSpec& d : kDisturbances) k.emplace_back(d.key);
    return k;
  }();
  return keys;
}

DesignKey DesignKey::Resolve(const std::string& key, const std::string& origin) {
  DesignKey k;
  if (FindDisturbance(key) != nullptr) {
    k.key_ = key;
    return k;
  }
  if (key.rfind("gust.", 0) == 0 || key.rfind("release.", 0) == 0 ||
      key.rfind("dropout.", 0) == 0) {
    std::string names;
    for (const std::string& d : DisturbanceKeys()) names += (names.empty() ? "" : ", ") + d;
    throw InputError(origin + ": unknown disturbance parameter '" + key + "' (expected one of " +
                     names + ")");
  }
  try {
    k.ref_ = ParamRef::Resolve(key, origin);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) +
                     "; a disturbance parameter is one of gust.amplitude, gust.direction, "
                     "gust.elevation, gust.time, gust.rise, gust.hold, release.time, "
                     "dropout.time, dropout.duration");
  }
  if (!k.ref_.numeric()) {
    throw InputError(origin + ": key '" + k.ref_.key() + "' is not a number (" + k.ref_.expected() +
                     "); a factor needs a numeric key");
  }
  k.key_ = k.ref_.key();
  return k;
}

std::string DesignKey::unit() const {
  if (const DisturbanceSpec* d = FindDisturbance(key_)) return d->unit;
  return ref_.unit();
}

std::string DesignKey::label() const {
  const std::string u = unit();
  return u.empty() ? key_ : key_ + " [" + u + "]";
}

std::string DesignKey::expected() const {
  if (const DisturbanceSpec* d = FindDisturbance(key_)) return RangeText(*d);
  return ref_.expected();
}

void DesignKey::Check(const ScenarioConfig& config, double value) const {
  if (!std::isfinite(value)) throw std::invalid_argument("not a finite number");
  if (const DisturbanceSpec* d = FindDisturbance(key_)) {
    if (value < d->lo || value > d->hi || (d->lo_open && value == d->lo)) {
      throw std::invalid_argument("expected a value in " + RangeText(*d));
    }
    const bool is_time = std::strstr(d->key, ".time") != nullptr;
    if (is_time && value >= config.episode.duration) {
      throw std::invalid_argument(
          "expected a time before the end of the episode (episode.duration " +
          FormatShort(config.episode.duration) + " s)");
    }
    return;
  }
  ScenarioConfig copy = config;
  ref_.SetNumber(copy, value);
}

std::vector<std::string> EpisodeDesign::names() const {
  std::vector<std::string> n;
  for (const DesignKey& k : keys) n.push_back(k.key());
  return n;
}

std::uint64_t EpisodeDesign::Hash() const {
  std::string text = "design=" + kind + "\n";
  for (const DesignKey& k : keys) text += "key=" + k.key() + "\n";
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (double v : values[i]) text += FormatDouble(v) + ",";
    text += std::to_string(seeds[i]) + "\n";
  }
  return Fnv1a64(text);
}

void EpisodeDesign::Validate() const {
  if (values.size() != seeds.size()) {
    throw std::logic_error("EpisodeDesign: " + std::to_string(values.size()) + " rows, " +
                           std::to_string(seeds.size()) + " seeds");
  }
  for (const std::vector<double>& row : values) {
    if (row.size() != keys.size()) throw std::logic_error("EpisodeDesign: a row of another width");
  }
}

std::vector<std::string> DisturbanceEvents(
    const std::vector<std::pair<std::string, double>>& values) {
  std::map<std::string, double> v;
  for (const DisturbanceSpec& d : kDisturbances) v[d.key] = d.fallback;
  bool gust = false, release = false, dropout = false;
  for (const auto& [key, value] : values) {
    if (FindDisturbance(key) == nullptr) continue;
    v[key] = value;
    gust = gust || key.rfind("gust.", 0) == 0;
    release = release || key.rfind("release.", 0) == 0;
    dropout = dropout || key.rfind("dropout.", 0) == 0;
  }
  std::vector<std::string> events;
  if (gust) {
    const double a = v["gust.amplitude"];
    const double az = v["gust.direction"] * kPi / 180.0;
    const double el = v["gust.elevation"] * kPi / 180.0;
    // components rounded to 1e-12 m/s: cos(90 deg) is 6e-17, not 0
    const auto component = [](double x) { return std::round(x * 1e12) / 1e12; };
    events.push_back(
        FormatDouble(v["gust.time"]) +
        " wind.gust amplitude=" + FormatDouble(component(a * std::cos(el) * std::cos(az))) + "," +
        FormatDouble(component(a * std::cos(el) * std::sin(az))) + "," +
        FormatDouble(component(a * std::sin(el))) + " rise=" + FormatDouble(v["gust.rise"]) +
        " hold=" + FormatDouble(v["gust.hold"]));
  }
  if (release) events.push_back(FormatDouble(v["release.time"]) + " payload.release");
  if (dropout) {
    events.push_back(FormatDouble(v["dropout.time"]) +
                     " mocap.dropout duration=" + FormatDouble(v["dropout.duration"]));
  }
  return events;
}

std::vector<std::string> EpisodeDesign::Apply(ScenarioConfig* config, std::int64_t index) const {
  const std::vector<double>& row = values.at(static_cast<std::size_t>(index));
  std::vector<std::string> text;
  std::vector<std::pair<std::string, double>> disturbance;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    text.push_back(FormatDouble(row[k]));
    if (keys[k].disturbance()) {
      keys[k].Check(*config, row[k]);
      disturbance.emplace_back(keys[k].key(), row[k]);
    } else {
      keys[k].ref().SetNumber(*config, row[k]);
    }
  }
  int n = 0;
  for (const std::string& e : DisturbanceEvents(disturbance)) {
    config->events.push_back({"design " + std::to_string(++n), e, "the design's " + kind});
  }
  return text;
}

}  // namespace deltabench::bench
