#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/episode/episode.h"
#include "bench/montecarlo/batch.h"
#include "bench/scenario/scenario_config.h"

/// PNG frames of an episode rendered headless (bench/render, EGL), shared by `snapshot`,
/// `run --snapshot-at` and `batch --snapshot-at`. Rendering is optional at run time:
/// without a working EGL the snapshotter cannot be built and says what is missing; the
/// episode itself does not depend on it (an observer of the ticks, nothing more).
namespace deltabench::bench {

/// What to render: frames by physics tick, the camera preset and the image size.
struct SnapshotSpec {
  /// tick -> file name (inside the output directory), e.g. 400 -> "snapshot_t001.000.png"
  std::map<std::int64_t, std::string> frames;
  std::string camera{"chase"};  ///< chase | side | top | effector
  int width{1280};              ///< px
  int height{720};              ///< px
};

/// An image or window size in pixels.
struct ImageSize {
  int width{0};
  int height{0};
};

/// Parses "WIDTHxHEIGHT" (each in [16, 8192]): snapshot images and the viewer's window.
/// Throws InputError naming `option`.
ImageSize ParseImageSize(const std::string& text, const std::string& option);

/// Adds frames at the times "T1,T2,..." [s] (each in [0, duration]), named
/// "<prefix>t<SSS.sss>.png". Throws InputError naming `option` and the bad item.
void AddSnapshotTimes(const std::string& text, const std::string& option, double duration,
                      double dt, const std::string& prefix, SnapshotSpec* spec);

/// Adds a frame every `every` seconds from 0 to `duration`, numbered in order:
/// "<prefix>00000.png", "<prefix>00001.png", ... (the pattern "<prefix>%05d.png").
/// Throws InputError when `every` is not at least one physics tick `dt`.
void AddSnapshotEvery(double every, double duration, double dt, const std::string& prefix,
                      SnapshotSpec* spec);

/// What the frames of an episode draw, recorded while it flew in a process of its own
/// (EpisodeSnapshotter::FlyInChild): body poses, the paths and the overlay's figures.
struct SnapshotRecording;

/// Renders the frames of `spec` while an episode flies and writes them (atomically: a
/// ".partial" file, then a rename) into an output directory.
class EpisodeSnapshotter {
 public:
  /// Checks the camera name and creates (or reuses: one EGL context per process) the
  /// renderer. Throws InputError "rendering unavailable: ..." naming what is missing
  /// (library, EGL extension, driver) when there is no working EGL or the build has no
  /// renderer, and for a bad camera name. Writes nothing.
  EpisodeSnapshotter(const ScenarioConfig& config, SnapshotSpec spec, std::string out_dir);
  ~EpisodeSnapshotter();
  EpisodeSnapshotter(const EpisodeSnapshotter&) = delete;
  EpisodeSnapshotter& operator=(const EpisodeSnapshotter&) = delete;

  /// Installs the tick observer on `options` (after any observer already there).
  void Attach(EpisodeOptions* options);

  /// Flies the episode of `config` in a child process (RunInChild: a process group of its
  /// own, at most `time_limit_s` s counted without the time the command was stopped) and
  /// brings back, through its pipe, what each frame of `spec` draws; nothing is rendered
  /// or written there, so the controller (a plug-in's code) never runs in this process.
  /// Throws std::runtime_error naming the controller (its plug-in's path) and how its
  /// process ended when it crashed, exited or ran past its limit (`timeout_name`, e.g.
  /// "--episode-timeout"); InputError or std::runtime_error for what the episode threw.
  static std::shared_ptr<const SnapshotRecording> FlyInChild(const ScenarioConfig& config,
                                                             const SnapshotSpec& spec,
                                                             double time_limit_s,
                                                             const std::string& timeout_name);
  /// Renders and writes the recorded frames (the bytes are those Attach writes while the
  /// episode flies here); returns how the episode ended and its reason in `reason`.
  EpisodeStatus WriteFrames(const SnapshotRecording& flight, std::string* reason);

  /// Paths written so far, in time order.
  [[nodiscard]] const std::vector<std::string>& written() const;
  /// Frames requested that the episode did not reach (it ended early).
  [[nodiscard]] std::size_t missing() const;
  /// "N frames WxH via <renderer>, M ms per frame" (render, read-back, PNG, file; the
  /// first frame also pays the driver's one-time shader compilation).
  [[nodiscard]] std::string Describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Whether rendering works in this process, checked in a short-lived child process so
/// that the caller holds no GL context (and no driver threads) before it forks workers.
/// Returns "" when it does, else what is missing.
std::string ProbeRenderingInChild();

/// Assembles the numbered frames "<dir>/<prefix>%05d.png" into an H.264 MP4 at `fps`
/// frames per second with ffmpeg. Throws InputError when ffmpeg is not installed and
/// std::runtime_error when it fails.
void AssembleVideo(const std::string& dir, const std::string& prefix, double fps,
                   const std::string& mp4_path);

/// The snapshots `run` and `batch` are asked for, as their user wrote them (the command
/// line's --snapshot-at, --camera and --size: bench/cli/snapshot_options.h).
struct SnapshotArgs {
  std::string at;  ///< "T1,T2,..." [s]; empty: no snapshots
  std::string camera{"chase"};
  std::string size{"1280x720"};
};

/// `run --snapshot-at`: a snapshotter writing OUT_DIR/snapshot_tSSS.sss.png, or null when
/// no snapshot was asked for. Throws InputError for bad times, size or camera, a missing
/// --out, or no working EGL ("rendering unavailable: ..."). Writes nothing.
std::unique_ptr<EpisodeSnapshotter> MakeRunSnapshotter(const SnapshotArgs& a,
                                                       const ScenarioConfig& config,
                                                       const std::string& out_dir);

/// `batch --snapshot-at`, before the batch runs: checks the times, size and camera and
/// (in a child process, see ProbeRenderingInChild) that rendering works. Throws
/// InputError. Does nothing when no snapshot was asked for.
void CheckBatchSnapshots(const SnapshotArgs& a, const ScenarioConfig& config);

/// `batch --snapshot-at`, after the batch: re-runs (episodes are deterministic by seed)
/// the first episode (index 0) and the worst one by base RMSE (largest base_rmse among the
/// rows of episodes.csv that have one, failed flights included) and writes their frames as
/// OUT/snapshots/episodeNNNNNN_tSSS.sss.png. Prints what it wrote and warns on `err` when a
/// re-run does not reproduce its row's base RMSE.
void WriteBatchSnapshots(const SnapshotArgs& a, const BatchCell& cell, const BatchOptions& options,
                         std::ostream& out, std::ostream& err);

}  // namespace deltabench::bench
