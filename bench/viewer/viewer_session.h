#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench/scenario/events.h"
#include "bench/scenario/scenario_config.h"
#include "physics/aerial_manipulator.h"

namespace deltabench::viewer {

/// What the viewer draws: the state of the episode after its latest tick, copied by the
/// episode thread (world frame W, SI units).
struct Frame {
  std::int64_t tick{-1};  ///< physics tick of the state (-1: nothing flown yet)
  double t{0.0};          ///< s, tick * dt
  std::vector<physics::BodyPose> poses;
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};      ///< m
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d p_WE{Eigen::Vector3d::Zero()};      ///< m, end-effector
  Eigen::Vector3d p_WE_des{Eigen::Vector3d::Zero()};  ///< m, desired end-effector
  Eigen::Vector3d wind_W{Eigen::Vector3d::Zero()};    ///< m/s, wind at the base
  /// the flight computer's state estimate of the base pose (valid once it started)
  bool estimate_valid{false};
  Eigen::Vector3d p_WB_est{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q_WB_est{Eigen::Quaterniond::Identity()};
  bool payload_attached{false};
  std::string controller;  ///< the controller flying now
  /// trajectories [m], one point every Session::kTrailPeriod ticks
  std::vector<Eigen::Vector3d> base_path, base_ref, ee_path, ee_ref;
  /// |p_WB - p_ref| and |p_WE - p_WE,des| [mm], one sample every kTrailPeriod ticks
  std::vector<float> base_error_mm, ee_error_mm;
  bool finished{false};  ///< the episode has ended (ran out, failed, or an event was bad)
  std::string status;    ///< "running", or the end status and reason
};

/// One episode flown in its own thread under the control of a UI: RunEpisode paced from
/// its on_tick hook (the episode runs only up to allowed_tick), live changes fed in as
/// events through EpisodeOptions::live_events and recorded as "T NAME ..." (RecordedText),
/// so that `deltabench run CONFIG --event TEXT ...` with the recorded texts flies exactly
/// the same episode. Thread-safe: every public method may be called from the UI thread
/// while the episode thread flies.
class Session {
 public:
  static constexpr std::int64_t kTrailPeriod = 10;   ///< ticks between trail / plot samples
  static constexpr std::size_t kMaxSamples = 4000;   ///< trail / plot samples kept

  explicit Session(bench::ScenarioConfig config);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Scripted changes (`--script`), applied as if made live at their ticks (events whose
  /// tick has passed when they are given apply at the next tick). Kept over Restart.
  void SetScript(std::vector<bench::Event> script);
  /// (Re)starts the episode at t = 0, paused at tick 0, forgetting the live events
  /// recorded so far (reset); the script applies again.
  void Restart();
  /// Stops the episode thread (idempotent).
  void Stop();

  /// The episode may fly until its state is at tick `tick` (it waits there).
  void SetAllowedTick(std::int64_t tick);
  [[nodiscard]] std::int64_t allowed_tick() const;

  /// Queues a live change "NAME [ARG ...]" (events.h syntax, no time): it applies at the
  /// next tick the episode reaches. Returns "" when queued, else why not (syntax, or a
  /// payload release / attach that does not fit the payload state).
  std::string Submit(const std::string& body);

  /// Telemetry CSV of the episodes flown from now on (EpisodeOptions::telemetry_path; ""
  /// none). Complete only for an episode that ran to its end (not stopped).
  void SetTelemetryPath(std::string path);

  /// Every event applied so far (script and live), as RecordedText, in order.
  [[nodiscard]] std::vector<std::string> Recorded() const;
  /// The same events as applied (tick set), in order.
  [[nodiscard]] std::vector<bench::Event> Applied() const;
  /// Messages about changes that were dropped (they did not fit the state when due).
  [[nodiscard]] std::vector<std::string> Dropped() const;
  /// A copy of the latest frame.
  [[nodiscard]] Frame Snapshot() const;

 private:
  void Fly();

  const bench::ScenarioConfig config_;
  std::vector<bench::Event> script_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::thread thread_;
  bool stop_{false};
  std::int64_t allowed_tick_{0};
  std::size_t next_script_{0};
  std::vector<bench::Event> pending_;
  std::string telemetry_path_;
  std::vector<std::string> recorded_;
  std::vector<bench::Event> applied_;
  std::vector<std::string> dropped_;
  Frame frame_;
};

}  // namespace deltabench::viewer

namespace deltabench::viewer {

/// Reads an event script: one event "T NAME [ARG ...]" per line (bench/events.h syntax),
/// blank lines and lines starting with '#' ignored — the format Session's recording is
/// saved in. Checks the script as a sequence together with the config's own [events]
/// (bench::ResolveEvents). Throws bench::InputError naming the file and line.
std::vector<bench::Event> ReadEventScript(const std::string& path,
                                          const bench::ScenarioConfig& config);

/// Writes `texts` (RecordedText lines) as an event script with a comment header saying
/// how to replay it. Throws bench::InputError if the file cannot be written.
void WriteEventScript(const std::string& path, const std::vector<std::string>& texts,
                      const std::string& header);

}  // namespace deltabench::viewer
