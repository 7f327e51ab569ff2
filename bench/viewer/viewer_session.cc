#include "bench/viewer/viewer_session.h"

#include <algorithm>
#include <exception>
#include <fstream>
#include <utility>

#include "bench/episode/episode.h"
#include "bench/io/errors.h"
#include "bench/scenario/params.h"

namespace deltabench::viewer {
namespace {

template <typename T>
void PushCapped(std::vector<T>* v, const T& value) {
  if (v->size() >= Session::kMaxSamples) v->erase(v->begin(), v->begin() + Session::kMaxSamples / 4);
  v->push_back(value);
}

bool IsRelease(const bench::Event& e) { return e.kind == bench::EventKind::kPayloadRelease; }
bool IsAttach(const bench::Event& e) { return e.kind == bench::EventKind::kPayloadAttach; }

}  // namespace

Session::Session(bench::ScenarioConfig config) : config_(std::move(config)) {}

Session::~Session() { Stop(); }

void Session::SetScript(std::vector<bench::Event> script) {
  std::stable_sort(script.begin(), script.end(),
                   [](const bench::Event& a, const bench::Event& b) { return a.tick < b.tick; });
  std::lock_guard<std::mutex> lock(mutex_);
  script_ = std::move(script);
}

void Session::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Session::Restart() {
  Stop();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
    allowed_tick_ = 0;
    next_script_ = 0;
    pending_.clear();
    recorded_.clear();
    applied_.clear();
    dropped_.clear();
    frame_ = Frame{};
    frame_.controller = config_.controller;
    frame_.status = "running";
  }
  thread_ = std::thread([this] { Fly(); });
}

void Session::SetAllowedTick(std::int64_t tick) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    allowed_tick_ = tick;
  }
  wake_.notify_all();
}

std::int64_t Session::allowed_tick() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return allowed_tick_;
}

std::string Session::Submit(const std::string& body) {
  bench::Event e;
  try {
    e = bench::ParseEvent("0 " + body, "viewer", config_);
  } catch (const bench::InputError& ex) {
    return ex.what();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (frame_.finished) return "the episode has ended (reset to fly again)";
  bool attached = frame_.payload_attached;
  for (const bench::Event& p : pending_) {
    if (IsRelease(p)) attached = false;
    if (IsAttach(p)) attached = true;
  }
  if (IsRelease(e) && !attached) return "no payload is attached (nothing to release)";
  if (IsAttach(e) && attached) return "a payload is already attached (release it first)";
  pending_.push_back(std::move(e));
  return {};
}

void Session::SetTelemetryPath(std::string path) {
  std::lock_guard<std::mutex> lock(mutex_);
  telemetry_path_ = std::move(path);
}

std::vector<bench::Event> Session::Applied() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return applied_;
}

std::vector<std::string> Session::Recorded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return recorded_;
}

std::vector<std::string> Session::Dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

Frame Session::Snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frame_;
}

void Session::Fly() {
  const double dt = config_.vehicle.world.dt;
  bench::EpisodeOptions options;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    options.telemetry_path = telemetry_path_;
  }
  options.live_events = [&](std::int64_t k, std::vector<bench::Event>* out) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<bench::Event> due;
    while (next_script_ < script_.size() && script_[next_script_].tick <= k) {
      due.push_back(script_[next_script_++]);
    }
    for (bench::Event& e : pending_) due.push_back(std::move(e));
    pending_.clear();
    // drop what does not fit the payload state (the episode would end with an error)
    bool attached = frame_.tick < 0 ? config_.vehicle.payload.mass > 0.0 : frame_.payload_attached;
    for (bench::Event& e : due) {
      if ((IsRelease(e) && !attached) || (IsAttach(e) && attached)) {
        dropped_.push_back("t = " + FormatDouble(static_cast<double>(k) * dt) + ": " +
                           e.body + ": " +
                           (attached ? "a payload is already attached" : "no payload attached"));
        continue;
      }
      if (IsRelease(e)) attached = false;
      if (IsAttach(e)) attached = true;
      if (e.kind == bench::EventKind::kControllerSwitch) frame_.controller = e.controller;
      e.tick = k;
      recorded_.push_back(bench::RecordedText(e, dt));
      applied_.push_back(e);
      out->push_back(std::move(e));
    }
  };
  // after every tick: the frame the UI draws, then a wait until the UI allows the next tick
  // (or stops the flight)
  bool stopped = false;
  options.on_tick = [&](const bench::TickView& v) {
    const physics::TruthState& s = v.sim.state();
    std::unique_lock<std::mutex> lock(mutex_);
    Frame& f = frame_;
    f.tick = s.tick;
    f.t = s.t;
    f.poses = v.sim.BodyPoses();
    f.p_WB = s.p_WB;
    f.q_WB = s.q_WB;
    f.p_WE = s.p_WE;
    f.p_WE_des = v.p_WE_des;
    f.wind_W = s.wind_W;
    f.estimate_valid = v.estimate.valid;
    f.p_WB_est = v.estimate.p_WB;
    f.q_WB_est = v.estimate.q_WB;
    f.payload_attached = v.sim.payload_attached();
    if (s.tick % kTrailPeriod == 0) {
      PushCapped(&f.base_path, s.p_WB);
      PushCapped(&f.base_ref, v.reference.p_WB);
      PushCapped(&f.ee_path, s.p_WE);
      PushCapped(&f.ee_ref, v.p_WE_des);
      PushCapped(&f.base_error_mm, static_cast<float>(1e3 * (s.p_WB - v.reference.p_WB).norm()));
      PushCapped(&f.ee_error_mm, static_cast<float>(1e3 * (s.p_WE - v.p_WE_des).norm()));
    }
    wake_.notify_all();  // the UI may wait for a tick
    wake_.wait(lock, [&] { return stop_ || s.tick < allowed_tick_; });
    stopped = stop_;
  };
  std::string status;
  try {
    bench::Episode episode(config_, options);
    while (!stopped && episode.Step()) {
    }
    const bench::EpisodeResult r = episode.Finish();
    status = stopped ? std::string("stopped")
                     : bench::StatusName(r.status) + (r.reason.empty() ? "" : ": " + r.reason);
  } catch (const std::exception& e) {
    status = std::string("error: ") + e.what();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  frame_.finished = true;
  frame_.status = status;
}

}  // namespace deltabench::viewer

namespace deltabench::viewer {

std::vector<bench::Event> ReadEventScript(const std::string& path,
                                          const bench::ScenarioConfig& config) {
  bench::ScenarioConfig check = config;
  std::vector<bench::Event> events;
  for (const bench::EventEntry& e : bench::ReadEventScript(path, "--script")) {
    events.push_back(bench::ParseEvent(e.text, e.origin, config));
    check.events.push_back(e);
  }
  (void)bench::ResolveEvents(check);  // the sequence fits the payload state and duration
  return events;
}

void WriteEventScript(const std::string& path, const std::vector<std::string>& texts,
                      const std::string& header) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw bench::InputError("--save-events '" + path + "': cannot be written");
  out << header;
  for (const std::string& t : texts) out << t << "\n";
  out.flush();
  if (!out) throw bench::InputError("--save-events '" + path + "': write failed");
}

}  // namespace deltabench::viewer
