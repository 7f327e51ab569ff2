// deltabench snapshot: PNG frames of an episode at chosen times, rendered headless (EGL).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <set>

#include "bench/commands.h"
#include "bench/episode.h"
#include "bench/errors.h"
#include "bench/options.h"
#include "bench/outputs.h"
#include "bench/param_types.h"
#include "bench/scenario.h"

#ifdef DELTABENCH_HAVE_RENDER
#include "bench/render/camera.h"
#include "bench/render/image.h"
#include "bench/render/offscreen_renderer.h"
#include "bench/render/scene_builder.h"
#endif

namespace deltabench::bench {
namespace {

std::pair<int, int> ParseSize(const std::string& s) {
  int w = 0;
  int h = 0;
  char x = 0;
  char rest = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') ||
      w < 16 || h < 16 || w > 8192 || h > 8192) {
    throw InputError("--size '" + s + "': expected WIDTHxHEIGHT, each in [16, 8192] (e.g. 1280x720)");
  }
  return {w, h};
}

}  // namespace

int SnapshotCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description desc("options");
  std::string config_path, at, camera = "chase", size = "1280x720", out_dir;
  std::vector<std::string> sets;
  double every = 0.0;
  desc.add_options()("help,h", "this text")("config", po::value(&config_path), "scenario file")(
      "at", po::value(&at), "times [s], comma-separated: --at 1.0,2.5,4.0")(
      "snapshot-every", po::value(&every), "a frame every DT seconds (frame sequence)")(
      "camera", po::value(&camera), "chase | side | top | effector")(
      "size", po::value(&size), "image size WIDTHxHEIGHT (default 1280x720)")(
      "set", po::value(&sets)->composing(), "override a key")(
      "out", po::value(&out_dir), "output directory for the PNG files");
  po::positional_options_description pos;
  pos.add("config", 1);
  const po::variables_map vm = ParseArgs("snapshot", args, desc, pos);
  if (vm.count("help")) {
    PrintHelp(out,
              "snapshot CONFIG (--at T1,T2,... | --snapshot-every DT) [--camera chase] "
              "[--size 1280x720] --out DIR",
              "Flies the episode and renders PNG frames at the given times, headless (EGL:\n"
              "an NVIDIA device when present, else Mesa's software renderer). Frames are\n"
              "DIR/snapshot_tSSS.sss.png.",
              desc);
    return kExitOk;
  }
  if (config_path.empty()) throw InputError("deltabench snapshot: missing CONFIG");
  if (out_dir.empty()) throw InputError("deltabench snapshot: missing --out DIR");
  if (at.empty() == (every <= 0.0)) {
    throw InputError("deltabench snapshot: give --at T1,T2,... or --snapshot-every DT (> 0)");
  }
  const ScenarioConfig config = LoadScenario(config_path, sets);
  const double dt = config.vehicle.world.dt;
  std::set<std::int64_t> ticks;
  if (!at.empty()) {
    for (const std::string& item : SplitList(at)) {
      double t = 0.0;
      try {
        t = ParseNumber(item);
      } catch (const std::invalid_argument&) {
        throw InputError("--at '" + at + "': '" + item + "' is not a number");
      }
      if (t < 0.0 || t > config.episode.duration) {
        throw InputError("--at " + item + ": expected a time in [0, episode.duration = " +
                         FormatDouble(config.episode.duration) + "] s");
      }
      ticks.insert(std::llround(t / dt));
    }
  } else {
    const auto n = static_cast<std::int64_t>(std::floor(config.episode.duration / every + 1e-9));
    for (std::int64_t i = 0; i <= n; ++i) ticks.insert(std::llround(static_cast<double>(i) * every / dt));
  }
  const auto [width, height] = ParseSize(size);

#ifndef DELTABENCH_HAVE_RENDER
  (void)err;
  (void)width;
  (void)height;
  throw InputError("deltabench snapshot: this build has no renderer (needs libepoxy-dev and "
                   "libpng-dev at build time)");
#else
  render::Camera::Preset preset;
  try {
    preset = render::Camera::ParsePreset(camera);
  } catch (const std::invalid_argument&) {
    throw InputError("--camera '" + camera + "': expected chase, side, top or effector");
  }
  std::string why;
  std::unique_ptr<render::OffscreenRenderer> renderer = render::OffscreenRenderer::Create(&why);
  if (!renderer) throw InputError("deltabench snapshot: rendering unavailable: " + why);
  PrepareOutputDir(out_dir);

  std::vector<Eigen::Vector3d> base_path, base_ref, ee_path, ee_ref;
  std::vector<std::string> written;
  std::int64_t tick = 0;
  double render_s = 0.0;
  EpisodeOptions options;
  options.on_tick = [&](const TickView& v) {
    const physics::TruthState& s = v.sim.state();
    tick = s.tick;
    if (s.tick % 10 == 0) {
      base_path.push_back(s.p_WB);
      base_ref.push_back(v.reference.p_WB);
      ee_path.push_back(s.p_WE);
      ee_ref.push_back(v.p_WE_des);
    }
    if (!ticks.count(s.tick)) return;
    const auto start = std::chrono::steady_clock::now();
    render::SceneBuilder builder(config.vehicle);
    builder.AddVehicle(v.sim.BodyPoses());
    builder.AddTrajectory(base_ref, render::TrajectoryKind::kBaseReference);
    builder.AddTrajectory(base_path, render::TrajectoryKind::kBaseActual);
    if (config.vehicle.arm.enabled) {
      builder.AddTrajectory(ee_ref, render::TrajectoryKind::kEffectorReference);
      builder.AddTrajectory(ee_path, render::TrajectoryKind::kEffectorActual);
    }
    builder.SetWind(s.p_WB + Eigen::Vector3d(0.0, 0.0, 0.35), s.wind_W);
    builder.SetOverlay(s.t, config.controller, (s.p_WB - v.reference.p_WB).norm(),
                       config.vehicle.arm.enabled ? (s.p_WE - v.p_WE_des).norm() : -1.0);
    const double yaw = std::atan2(2.0 * (s.q_WB.w() * s.q_WB.z() + s.q_WB.x() * s.q_WB.y()),
                                  1.0 - 2.0 * (s.q_WB.y() * s.q_WB.y() + s.q_WB.z() * s.q_WB.z()));
    const render::Camera cam = render::Camera::FromPreset(preset, s.p_WB, yaw, s.p_WE);
    const render::Image image = renderer->Render(builder.scene(), cam, width, height);
    char name[64];
    std::snprintf(name, sizeof name, "snapshot_t%07.3f.png", s.t);
    const std::string path = out_dir + "/" + name;
    render::WritePng(image, path + ".partial");
    std::filesystem::rename(path + ".partial", path);
    written.push_back(path);
    render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const EpisodeResult result = RunEpisode(config, options);
  for (const std::string& p : written) out << "wrote " << p << "\n";
  const std::size_t missing = ticks.size() - written.size();
  if (missing > 0) {
    err << "warning: the episode ended (" << StatusName(result.status) << ": " << result.reason
        << ") before " << missing << " of the requested times\n";
  }
  if (!written.empty()) {
    char line[160];
    std::snprintf(line, sizeof line, "%zu frames %dx%d via %s, %.0f ms per frame\n", written.size(),
                  width, height, renderer->description().c_str(),
                  1e3 * render_s / static_cast<double>(written.size()));
    out << line;
  }
  (void)tick;
  return result.status == EpisodeStatus::kOk ? kExitOk : kExitFailure;
#endif
}

}  // namespace deltabench::bench
