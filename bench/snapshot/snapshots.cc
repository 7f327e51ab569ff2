#include "bench/snapshot/snapshots.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "bench/io/atomic_file.h"
#include "bench/io/child_process.h"
#include "bench/io/errors.h"
#include "bench/io/subprocess.h"
#include "bench/montecarlo/randomize.h"
#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario.h"
#include "common/number_text.h"

#ifdef DELTABENCH_HAVE_RENDER
#include "bench/render/camera.h"
#include "bench/render/image.h"
#include "bench/render/offscreen_renderer.h"
#include "bench/render/scene_builder.h"
#endif

namespace deltabench::bench {

namespace {

std::string TimeName(const std::string& prefix, double t) {
  char name[64];
  std::snprintf(name, sizeof name, "t%07.3f.png", t);
  return prefix + name;
}

#ifdef DELTABENCH_HAVE_RENDER
// the camera preset named on the command line (--camera), or an InputError
render::Camera::Preset CameraPreset(const std::string& name) {
  try {
    return render::Camera::ParsePreset(name);
  } catch (const std::invalid_argument&) {
    throw InputError("--camera '" + name + "': expected chase, side, top or effector");
  }
}
#endif

}  // namespace

ImageSize ParseImageSize(const std::string& text, const std::string& option) {
  int w = 0;
  int h = 0;
  char x = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') ||
      w < 16 || h < 16 || w > 8192 || h > 8192) {
    throw InputError(option + " '" + text +
                     "': expected WIDTHxHEIGHT, each in [16, 8192] (e.g. 1280x720)");
  }
  return {w, h};
}

void AddSnapshotTimes(const std::string& text, const std::string& option, double duration,
                      double dt, const std::string& prefix, SnapshotSpec* spec) {
  const std::vector<std::string> items = SplitList(text);
  if (items.empty()) throw InputError(option + " '" + text + "': expected times [s], T1,T2,...");
  for (const std::string& item : items) {
    double t = 0.0;
    try {
      t = ParseNumber(item);
    } catch (const std::invalid_argument&) {
      throw InputError(option + " '" + text + "': '" + item + "' is not a number");
    }
    if (!(t >= 0.0 && t <= duration)) {
      throw InputError(option + " " + item + ": expected a time in [0, episode.duration = " +
                       FormatDouble(duration) + "] s");
    }
    const std::int64_t tick = std::llround(t / dt);
    spec->frames[tick] = TimeName(prefix, static_cast<double>(tick) * dt);
  }
}

void AddSnapshotEvery(double every, double duration, double dt, const std::string& prefix,
                      SnapshotSpec* spec) {
  if (!(every >= dt * (1.0 - 1e-9)) || !std::isfinite(every)) {
    throw InputError("--snapshot-every " + FormatDouble(every) +
                     ": expected a period [s] of at least one physics tick (world.dt = " +
                     FormatDouble(dt) + " s)");
  }
  const auto n = static_cast<std::int64_t>(std::floor(duration / every + 1e-9));
  if (n > 99999) {
    throw InputError("--snapshot-every " + FormatDouble(every) + ": " + std::to_string(n + 1) +
                     " frames, more than 100000");
  }
  for (std::int64_t i = 0; i <= n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%05lld.png", static_cast<long long>(i));
    spec->frames[std::llround(static_cast<double>(i) * every / dt)] = prefix + name;
  }
}

// ---- the snapshotter ------------------------------------------------------------------

// what one frame draws, taken from the episode at its tick
struct SnapshotFrame {
  std::int64_t tick{0};
  double t{0.0};                         // s
  std::vector<physics::BodyPose> poses;  // the bodies
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()}, p_WB_ref{Eigen::Vector3d::Zero()};
  Eigen::Vector3d p_WE{Eigen::Vector3d::Zero()}, p_WE_des{Eigen::Vector3d::Zero()};
  Eigen::Vector3d wind_W{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};
  std::size_t samples{0};  // path samples taken up to this tick
};

// An episode flown in a process of its own for its frames: how it ended, the frames and
// the paths' samples.
struct SnapshotRecording {
  EpisodeStatus status{EpisodeStatus::kOk};
  std::string reason;
  std::vector<SnapshotFrame> frames;
  std::vector<Eigen::Vector3d> base_path, base_ref, ee_path, ee_ref;
};

namespace {

// the recording as bytes (the pipe from the episode's process) and back; doubles bit for bit
class RecordingWriter {
 public:
  void Int(std::int64_t v) { Put(&v, sizeof v); }
  void Doubles(const double* v, std::size_t n) { Put(v, n * sizeof(double)); }
  void Vec(const Eigen::Vector3d& v) { Doubles(v.data(), 3); }
  void Text(const std::string& s) {
    Int(static_cast<std::int64_t>(s.size()));
    bytes_.append(s);
  }
  void Path(const std::vector<Eigen::Vector3d>& path) {
    Int(static_cast<std::int64_t>(path.size()));
    for (const Eigen::Vector3d& p : path) Vec(p);
  }
  std::string bytes_;

 private:
  void Put(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
};

class RecordingReader {
 public:
  explicit RecordingReader(const std::string& bytes) : bytes_(bytes) {}
  std::int64_t Int() {
    std::int64_t v = 0;
    Get(&v, sizeof v);
    return v;
  }
  std::size_t Count() {
    const std::int64_t n = Int();
    if (n < 0 || static_cast<std::size_t>(n) > bytes_.size()) Bad();
    return static_cast<std::size_t>(n);
  }
  void Doubles(double* v, std::size_t n) { Get(v, n * sizeof(double)); }
  Eigen::Vector3d Vec() {
    Eigen::Vector3d v;
    Doubles(v.data(), 3);
    return v;
  }
  std::string Text() {
    const std::size_t n = Count();
    if (at_ + n > bytes_.size()) Bad();
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::vector<Eigen::Vector3d> Path() {
    std::vector<Eigen::Vector3d> path(Count());
    for (Eigen::Vector3d& p : path) p = Vec();
    return path;
  }

 private:
  [[noreturn]] static void Bad() {
    throw std::runtime_error("snapshot: the episode's process sent a malformed recording");
  }
  void Get(void* p, std::size_t n) {
    if (at_ + n > bytes_.size()) Bad();
    std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  const std::string& bytes_;
  std::size_t at_{0};
};

std::string EncodeRecording(const SnapshotRecording& r) {
  RecordingWriter w;
  w.Int(static_cast<std::int64_t>(r.status));
  w.Text(r.reason);
  w.Path(r.base_path);
  w.Path(r.base_ref);
  w.Path(r.ee_path);
  w.Path(r.ee_ref);
  w.Int(static_cast<std::int64_t>(r.frames.size()));
  for (const SnapshotFrame& f : r.frames) {
    w.Int(f.tick);
    w.Doubles(&f.t, 1);
    w.Int(static_cast<std::int64_t>(f.poses.size()));
    for (const physics::BodyPose& b : f.poses) {
      w.Text(b.name);
      w.Vec(b.p_W);
      w.Doubles(b.q_W.coeffs().data(), 4);
      w.Vec(b.v_W);
      w.Vec(b.omega_W);
      w.Doubles(&b.mass, 1);
      w.Doubles(&b.length, 1);
    }
    for (const Eigen::Vector3d* v : {&f.p_WB, &f.p_WB_ref, &f.p_WE, &f.p_WE_des, &f.wind_W}) {
      w.Vec(*v);
    }
    w.Doubles(f.q_WB.coeffs().data(), 4);
    w.Int(static_cast<std::int64_t>(f.samples));
  }
  return w.bytes_;
}

SnapshotRecording DecodeRecording(const std::string& bytes) {
  RecordingReader in(bytes);
  SnapshotRecording r;
  r.status = static_cast<EpisodeStatus>(in.Int());
  r.reason = in.Text();
  r.base_path = in.Path();
  r.base_ref = in.Path();
  r.ee_path = in.Path();
  r.ee_ref = in.Path();
  r.frames.resize(in.Count());
  for (SnapshotFrame& f : r.frames) {
    f.tick = in.Int();
    in.Doubles(&f.t, 1);
    f.poses.resize(in.Count());
    for (physics::BodyPose& b : f.poses) {
      b.name = in.Text();
      b.p_W = in.Vec();
      in.Doubles(b.q_W.coeffs().data(), 4);
      b.v_W = in.Vec();
      b.omega_W = in.Vec();
      in.Doubles(&b.mass, 1);
      in.Doubles(&b.length, 1);
    }
    for (Eigen::Vector3d* v : {&f.p_WB, &f.p_WB_ref, &f.p_WE, &f.p_WE_des, &f.wind_W}) {
      *v = in.Vec();
    }
    in.Doubles(f.q_WB.coeffs().data(), 4);
    f.samples = static_cast<std::size_t>(in.Int());
  }
  return r;
}

}  // namespace

struct EpisodeSnapshotter::Impl {
  ScenarioConfig config;
  SnapshotSpec spec;
  std::string out_dir;
  std::vector<std::string> written;
  double seconds{0.0};
  std::string description;
#ifdef DELTABENCH_HAVE_RENDER
  render::Camera::Preset preset{};
  std::unique_ptr<render::OffscreenRenderer> renderer;
  std::vector<Eigen::Vector3d> base_path, base_ref, ee_path, ee_ref;

  std::vector<SnapshotFrame> recorded;  // OnTick's frames (drawn at once, then dropped)

  void OnTick(const TickView& v) {
    if (!RecordTick(v, &recorded)) return;
    Draw(recorded.back());
    recorded.clear();
  }

  // what the frame at this tick draws, added to `frames` (false when no frame is due); the
  // paths' samples (every 10th tick) kept in `base_path`, ... up to here
  bool RecordTick(const TickView& v, std::vector<SnapshotFrame>* frames) {
    const physics::TruthState& s = v.sim.state();
    if (s.tick % 10 == 0) {
      base_path.push_back(s.p_WB);
      base_ref.push_back(v.reference.p_WB);
      ee_path.push_back(s.p_WE);
      ee_ref.push_back(v.p_WE_des);
    }
    if (spec.frames.find(s.tick) == spec.frames.end()) return false;
    SnapshotFrame f;
    f.tick = s.tick;
    f.t = s.t;
    f.poses = v.sim.BodyPoses();
    f.p_WB = s.p_WB;
    f.p_WB_ref = v.reference.p_WB;
    f.p_WE = s.p_WE;
    f.p_WE_des = v.p_WE_des;
    f.wind_W = s.wind_W;
    f.q_WB = s.q_WB;
    f.samples = base_path.size();
    frames->push_back(std::move(f));
    return true;
  }

  // renders and writes one frame, its paths the first f.samples samples
  void Draw(const SnapshotFrame& f) {
    const auto frame = spec.frames.find(f.tick);
    if (frame == spec.frames.end()) return;
    const auto start = std::chrono::steady_clock::now();
    // the paths up to this tick, ending exactly at the current state
    const auto with_now = [&f](const std::vector<Eigen::Vector3d>& all,
                               const Eigen::Vector3d& now) {
      std::vector<Eigen::Vector3d> path(
          all.begin(), all.begin() + static_cast<std::ptrdiff_t>(std::min(f.samples, all.size())));
      path.push_back(now);
      return path;
    };
    render::SceneBuilder builder(config.vehicle);
    builder.AddEpisodeFrame(f.poses, with_now(base_ref, f.p_WB_ref), with_now(base_path, f.p_WB),
                            with_now(ee_ref, f.p_WE_des), with_now(ee_path, f.p_WE), f.p_WB,
                            f.wind_W);
    builder.SetOverlay(f.t, config.controller, (f.p_WB - f.p_WB_ref).norm(),
                       config.vehicle.arm.enabled ? (f.p_WE - f.p_WE_des).norm() : -1.0);
    const render::Camera cam =
        render::Camera::FromPreset(preset, f.p_WB, render::Yaw(f.q_WB), f.p_WE);
    const render::Image image = renderer->Render(builder.scene(), cam, spec.width, spec.height);
    const std::string path = out_dir + "/" + frame->second;
    const std::vector<std::uint8_t> png = render::EncodePng(image);
    WriteFileAtomic(path, std::string(png.begin(), png.end()));
    written.push_back(path);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
#endif
};

EpisodeSnapshotter::EpisodeSnapshotter(const ScenarioConfig& config, SnapshotSpec spec,
                                       std::string out_dir)
    : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  impl_->spec = std::move(spec);
  impl_->out_dir = std::move(out_dir);
#ifndef DELTABENCH_HAVE_RENDER
  throw InputError(
      "rendering unavailable: this build has no renderer (needs libepoxy-dev and libpng-dev at "
      "build time)");
#else
  impl_->preset = CameraPreset(impl_->spec.camera);
  std::string why;
  impl_->renderer = render::OffscreenRenderer::Create(&why);
  if (!impl_->renderer) throw InputError("rendering unavailable: " + why);
  const int max = impl_->renderer->max_size();
  if (impl_->spec.width > max || impl_->spec.height > max) {
    throw InputError("--size " + std::to_string(impl_->spec.width) + "x" +
                     std::to_string(impl_->spec.height) + ": this renderer's limit is " +
                     std::to_string(max) + " px");
  }
  impl_->description = impl_->renderer->description();
#endif
}

EpisodeSnapshotter::~EpisodeSnapshotter() = default;

void EpisodeSnapshotter::Attach(EpisodeOptions* options) {
#ifdef DELTABENCH_HAVE_RENDER
  std::function<void(const TickView&)> previous = options->on_tick;
  Impl* impl = impl_.get();
  options->on_tick = [previous, impl](const TickView& v) {
    if (previous) previous(v);
    impl->OnTick(v);
  };
#else
  (void)options;
#endif
}

std::shared_ptr<const SnapshotRecording> EpisodeSnapshotter::FlyInChild(
    const ScenarioConfig& config, const SnapshotSpec& spec, double time_limit_s,
    const std::string& timeout_name) {
  // the frames' state recorded in the episode's process (no renderer there), drawn here
  const ChildEnd end = RunInChild(
      [&config, &spec]() -> std::string {
        try {
          Impl impl;
          impl.config = config;
          impl.spec = spec;
          SnapshotRecording rec;
          EpisodeOptions options;
#ifdef DELTABENCH_HAVE_RENDER
          options.on_tick = [&impl, &rec](const TickView& v) {
            (void)impl.RecordTick(v, &rec.frames);
          };
#endif
          const EpisodeResult result = RunEpisode(config, options);
          rec.status = result.status;
          rec.reason = result.reason;
#ifdef DELTABENCH_HAVE_RENDER
          rec.base_path = std::move(impl.base_path);
          rec.base_ref = std::move(impl.base_ref);
          rec.ee_path = std::move(impl.ee_path);
          rec.ee_ref = std::move(impl.ee_ref);
#endif
          return "ok\n" + EncodeRecording(rec);
        } catch (const InputError& e) {
          return std::string("input\n") + e.what();
        } catch (const std::exception& e) {
          return std::string("error\n") + e.what();
        }
      },
      time_limit_s, "db-snapshot");
  if (!end.returned) {
    const std::string who = config.controller_plugin.empty()
                                ? "controller '" + config.controller + "'"
                                : "controller plug-in '" + config.controller_plugin + "'";
    const std::string how = end.timed_out ? "did not finish within " + FormatShort(time_limit_s) +
                                                " s (" + timeout_name +
                                                "; a controller that never returns?) and was killed"
                                          : end.Describe();
    throw std::runtime_error(
        who + ": the process flying the episode with it " + how +
        (end.from_outside ? "" : " (a fault of the controller under test, or of the bench)") +
        "; no frame was written");
  }
  const std::size_t nl = end.result.find('\n');
  const std::string kind = end.result.substr(0, nl);
  const std::string text = nl == std::string::npos ? "" : end.result.substr(nl + 1);
  if (kind == "input") throw InputError(text);
  if (kind != "ok") throw std::runtime_error(text);
  return std::make_shared<const SnapshotRecording>(DecodeRecording(text));
}

EpisodeStatus EpisodeSnapshotter::WriteFrames(const SnapshotRecording& flight,
                                              std::string* reason) {
#ifdef DELTABENCH_HAVE_RENDER
  impl_->base_path = flight.base_path;
  impl_->base_ref = flight.base_ref;
  impl_->ee_path = flight.ee_path;
  impl_->ee_ref = flight.ee_ref;
  for (const SnapshotFrame& f : flight.frames) impl_->Draw(f);
#endif
  if (reason) *reason = flight.reason;
  return flight.status;
}

const std::vector<std::string>& EpisodeSnapshotter::written() const { return impl_->written; }

std::size_t EpisodeSnapshotter::missing() const {
  return impl_->spec.frames.size() - impl_->written.size();
}

std::string EpisodeSnapshotter::Describe() const {
  const std::size_t n = impl_->written.size();
  char line[512];
  std::snprintf(line, sizeof line, "%zu frame%s %dx%d via %s, %.0f ms per frame", n,
                n == 1 ? "" : "s", impl_->spec.width, impl_->spec.height,
                impl_->description.c_str(),
                n > 0 ? 1e3 * impl_->seconds / static_cast<double>(n) : 0.0);
  return line;
}

// ---- helpers ----------------------------------------------------------------------

std::string ProbeRenderingInChild() {
#ifndef DELTABENCH_HAVE_RENDER
  return "this build has no renderer (needs libepoxy-dev and libpng-dev at build time)";
#else
  int fds[2];
  if (::pipe(fds) != 0) return "cannot probe rendering (pipe failed)";
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return "cannot probe rendering (fork failed)";
  }
  if (pid == 0) {
    ::close(fds[0]);
    std::string why;
    const bool ok = render::OffscreenRenderer::Create(&why) != nullptr;
    if (!ok) {
      const char* p = why.data();
      std::size_t left = why.size();
      while (left > 0) {
        const ssize_t n = ::write(fds[1], p, left);
        if (n <= 0) break;
        p += n;
        left -= static_cast<std::size_t>(n);
      }
    }
    ::_exit(ok ? 0 : 1);
  }
  ::close(fds[1]);
  std::string message;
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0) {
      message.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (!message.empty()) return message;
  return "render: the EGL probe process died (" +
         std::string(WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                         : "exit " + std::to_string(WEXITSTATUS(status))) +
         ")";
#endif
}

void AssembleVideo(const std::string& dir, const std::string& prefix, double fps,
                   const std::string& mp4_path) {
  const std::string ffmpeg = FindOnPath("ffmpeg");
  if (ffmpeg.empty()) {
    throw InputError(
        "--video: ffmpeg is not installed (apt-get install ffmpeg); the frames are "
        "numbered so that `ffmpeg -framerate FPS -i " +
        dir + "/" + prefix + "%05d.png -pix_fmt yuv420p out.mp4` assembles them");
  }
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string partial = mp4_path + kTemporarySuffix + ".mp4";  // ffmpeg picks by extension
  const std::string log_path = mp4_path + ".log";
  // H.264 wants even dimensions; yuv420p plays everywhere
  std::vector<std::string> argv_s = {ffmpeg,       "-y",
                                     "-loglevel",  "error",
                                     "-framerate", rate,
                                     "-i",         dir + "/" + prefix + "%05d.png",
                                     "-vf",        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                     "-c:v",       "libx264",
                                     "-pix_fmt",   "yuv420p",
                                     "-movflags",  "+faststart",
                                     partial};
  const ToolRun run = RunTool(argv_s, log_path);
  if (!run.started) throw std::runtime_error("cannot start " + ffmpeg);
  if (!run.ok) {
    std::remove(partial.c_str());
    throw std::runtime_error("ffmpeg failed making " + mp4_path + ": " + run.log);
  }
  PublishFile(partial, mp4_path);
}

// ---- run and batch ------------------------------------------------------------------

namespace {

SnapshotSpec SpecFromArgs(const SnapshotArgs& a, const ScenarioConfig& config,
                          const std::string& prefix) {
  SnapshotSpec spec;
  spec.camera = a.camera;
  const ImageSize size = ParseImageSize(a.size, "--size");
  spec.width = size.width;
  spec.height = size.height;
  AddSnapshotTimes(a.at, "--snapshot-at", config.episode.duration, config.vehicle.world.dt, prefix,
                   &spec);
#ifdef DELTABENCH_HAVE_RENDER
  (void)CameraPreset(a.camera);
#endif
  return spec;
}

}  // namespace

std::unique_ptr<EpisodeSnapshotter> MakeRunSnapshotter(const SnapshotArgs& a,
                                                       const ScenarioConfig& config,
                                                       const std::string& out_dir) {
  if (a.at.empty()) return nullptr;
  if (out_dir.empty()) throw InputError("--snapshot-at needs --out DIR (the frames go there)");
  return std::make_unique<EpisodeSnapshotter>(config, SpecFromArgs(a, config, "snapshot_"),
                                              out_dir);
}

void CheckBatchSnapshots(const SnapshotArgs& a, const ScenarioConfig& config) {
  if (a.at.empty()) return;
  (void)SpecFromArgs(a, config, "");
  const std::string why = ProbeRenderingInChild();
  if (!why.empty()) throw InputError("--snapshot-at: rendering unavailable: " + why);
}

namespace {

// one episode of a batch flown again for its snapshots
struct SnapshotPick {
  std::size_t row{0};  // in episodes.csv
  std::string role;    // "first", "worst base RMSE", "first and worst base RMSE"
  double rmse{0.0};    // the row's base RMSE (NaN: none)
};

// The first episode (smallest index) and the worst by base RMSE (largest finite base_rmse),
// one pick when they are the same episode; none without rows or a base_rmse column.
std::vector<SnapshotPick> PickSnapshotEpisodes(const EpisodeTable& table) {
  const auto metric = std::find(table.metric_names.begin(), table.metric_names.end(), "base_rmse");
  if (table.index.empty() || metric == table.metric_names.end()) return {};
  const std::vector<double>& rmse =
      table.metrics[static_cast<std::size_t>(metric - table.metric_names.begin())];
  std::size_t first = 0;
  std::size_t worst = table.index.size();
  for (std::size_t row = 0; row < table.index.size(); ++row) {
    if (table.index[row] < table.index[first]) first = row;
    if (std::isfinite(rmse[row]) && (worst == table.index.size() || rmse[row] > rmse[worst])) {
      worst = row;
    }
  }
  std::vector<SnapshotPick> picks = {{first, "first", rmse[first]}};
  if (worst < table.index.size()) {
    if (worst == first) {
      picks[0].role = "first and worst base RMSE";
    } else {
      picks.push_back({worst, "worst base RMSE", rmse[worst]});
    }
  }
  return picks;
}

// Flies episode `index` (its config and seed) again with the snapshotter into `dir`; what it
// printed and warned, encoded for the parent ("SIZE_OF_OUT\nOUTERR"). Runs in a process of
// its own.
std::string FlySnapshotEpisode(const SnapshotArgs& a, const ScenarioConfig& config,
                               std::int64_t index, std::uint64_t seed, const SnapshotPick& pick,
                               const std::string& dir) {
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "episode%06lld_", static_cast<long long>(index));
  std::ostringstream fly_out;
  std::ostringstream fly_err;
  try {
    EpisodeSnapshotter snapshotter(config, SpecFromArgs(a, config, prefix), dir);
    EpisodeOptions eo;
    snapshotter.Attach(&eo);
    const EpisodeResult result = RunEpisode(config, eo);
    char line[256];
    std::snprintf(line, sizeof line, "episode %lld (%s, seed %llu, base RMSE %.3f mm): ",
                  static_cast<long long>(index), pick.role.c_str(),
                  static_cast<unsigned long long>(seed), result.metrics.base_rmse * 1e3);
    fly_out << line << snapshotter.Describe() << "\n";
    for (const std::string& p : snapshotter.written()) fly_out << "wrote " << p << "\n";
    if (std::isfinite(pick.rmse) &&
        std::abs(result.metrics.base_rmse - pick.rmse) > 1e-9 * std::max(1.0, pick.rmse)) {
      fly_err << "warning: episode " << index << " re-ran to base RMSE "
              << FormatDouble(result.metrics.base_rmse) << " m, episodes.csv has "
              << FormatDouble(pick.rmse) << " m\n";
    }
    if (snapshotter.missing() > 0) {
      fly_err << "warning: episode " << index << " ended (" << StatusName(result.status) << ": "
              << result.reason << ") before " << snapshotter.missing()
              << " of the requested times\n";
    }
  } catch (const std::exception& e) {
    fly_err << "warning: episode " << index << ": no snapshots (" << e.what() << ")\n";
  }
  const std::string text = fly_out.str();
  return std::to_string(text.size()) + "\n" + text + fly_err.str();
}

}  // namespace

void WriteBatchSnapshots(const SnapshotArgs& a, const BatchCell& cell, const BatchOptions& options,
                         std::ostream& out, std::ostream& err) {
  if (a.at.empty()) return;
  const EpisodeTable table = ReadEpisodeTable(cell.out_dir + "/episodes.csv");
  const std::vector<SnapshotPick> picks = PickSnapshotEpisodes(table);
  if (picks.empty()) return;
  const std::string dir = cell.out_dir + "/snapshots";
  PrepareOutputDir(dir);
  for (const SnapshotPick& pick : picks) {
    const std::int64_t index = table.index[pick.row];
    ScenarioConfig config = cell.scenario.config;
    const std::uint64_t seed = EpisodeSeed(options.seed, static_cast<std::uint64_t>(index));
    config.episode.seed = seed;
    (void)cell.scenario.randomizer.Apply(config, seed);
    ValidateScenario(config);
    // the episode flies again in a process of its own (with its own GL context), as the
    // batch's workers flew it: the controller under test may crash, exit or hang there
    const double limit = options.episode_timeout_s > 0.0
                             ? options.episode_timeout_s
                             : DefaultEpisodeTimeout(config.episode.duration);
    const ChildEnd end =
        RunInChild([&]() { return FlySnapshotEpisode(a, config, index, seed, pick, dir); }, limit,
                   "db-snapshots");
    if (!end.returned) {
      RemoveTemporaries(dir);
      err << "warning: episode " << index << ": no snapshots: the process flying it again "
          << (end.timed_out ? "ran past " + FormatShort(limit) + " s and was killed"
                            : end.Describe())
          << "\n";
      continue;
    }
    const std::size_t nl = end.result.find('\n');
    const std::size_t n = std::stoul(end.result.substr(0, nl));
    out << end.result.substr(nl + 1, n);
    err << end.result.substr(nl + 1 + n);
  }
}

}  // namespace deltabench::bench
