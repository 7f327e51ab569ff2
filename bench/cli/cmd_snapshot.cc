// deltabench snapshot: PNG frames of an episode at chosen times, rendered headless (EGL),
// or a frame sequence (optionally assembled into an MP4 with ffmpeg).

#include <cmath>
#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/mc_options.h"
#include "bench/cli/options.h"
#include "bench/episode/episode.h"
#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/io/output_dir.h"
#include "bench/io/subprocess.h"
#include "bench/montecarlo/batch.h"
#include "bench/scenario/param_types.h"
#include "bench/scenario/plugin_library.h"
#include "bench/scenario/scenario.h"
#include "bench/snapshot/snapshots.h"

namespace deltabench::bench {

int SnapshotCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine cl("snapshot");
  std::string config_path, at, camera = "chase", size = "1280x720", out_dir, video;
  std::vector<std::string> sets;
  double every = 0.0;
  double fps = 0.0;
  double episode_timeout = 0.0;
  cl.options().add_options()("config", po::value(&config_path), "scenario file")(
      "at", po::value(&at), "times [s], comma-separated: --at 1.0,2.5,4.0")(
      "snapshot-every", po::value(&every),
      "a frame every DT seconds from t = 0 (frame sequence DIR/frame_00000.png, ...)")(
      "video", po::value(&video),
      "with --snapshot-every: also assemble the frames into this MP4 (needs ffmpeg)")(
      "fps", po::value(&fps), "video frame rate (default 1 / DT: real time)")(
      "camera", po::value(&camera), "chase | side | top | effector")(
      "episode-timeout", po::value(&episode_timeout),
      "wall-clock limit [s] of the process flying the episode (default max(60, 20 x "
      "duration))")("size", po::value(&size), "image size WIDTHxHEIGHT (default 1280x720)")(
      "set", po::value(&sets)->composing(), "override a key")("out", po::value(&out_dir),
                                                              "output directory for the PNG files");
  cl.positional().add("config", 1);
  if (!cl.Parse(args, out,
                "snapshot CONFIG (--at T1,T2,... | --snapshot-every DT [--video OUT.mp4]) "
                "[--camera chase] [--size 1280x720] [--episode-timeout S] --out DIR",
                "Flies the episode and renders PNG frames at the given times, headless (EGL:\n"
                "an NVIDIA device when present, else Mesa's software renderer). Frames are\n"
                "DIR/snapshot_tSSS.sss.png for --at, DIR/frame_NNNNN.png (frame N at N * DT)\n"
                "for --snapshot-every. Exit 2 with what is missing when EGL does not work.\n"
                "The episode flies in a process of its own (its controller, a plug-in's code\n"
                "included, never runs in this one) and sends back what each frame draws; this\n"
                "process renders. A crash, exit or hang there: exit 1, no frame written."))
    return kExitOk;
  if (config_path.empty()) cl.Fail("missing CONFIG");
  if (out_dir.empty()) cl.Fail("missing --out DIR");
  if (at.empty() == (every <= 0.0)) {
    cl.Fail("give --at T1,T2,... or --snapshot-every DT (> 0)");
  }
  if (!video.empty() && every <= 0.0) {
    throw InputError("--video needs --snapshot-every DT (a frame sequence)");
  }
  if (cl.Given("fps") && !(fps > 0.0 && fps <= 1000.0)) {
    throw InputError("--fps " + FormatDouble(fps) + ": expected a frame rate in (0, 1000]");
  }
  CheckEpisodeTimeout(episode_timeout);
  if (episode_timeout > 0.0) SetPluginLoadTimeLimit(episode_timeout);
  const ScenarioConfig config = LoadScenario(config_path, sets);
  // the plug-in's load and the episode's construction checked in child processes
  if (!config.controller_plugin.empty()) (void)CheckEpisode(config, false);
  const double dt = config.vehicle.world.dt;
  SnapshotSpec spec;
  spec.camera = camera;
  const ImageSize image = ParseImageSize(size, "--size");
  spec.width = image.width;
  spec.height = image.height;
  const std::string frame_prefix = "frame_";
  if (!at.empty()) {
    AddSnapshotTimes(at, "--at", config.episode.duration, dt, "snapshot_", &spec);
  } else {
    AddSnapshotEvery(every, config.episode.duration, dt, frame_prefix, &spec);
  }
  if (!video.empty() && FindOnPath("ffmpeg").empty()) {
    throw InputError(
        "--video: ffmpeg is not installed (apt-get install ffmpeg); without --video "
        "the numbered frames DIR/frame_%05d.png are written and can be assembled "
        "later");
  }
  EpisodeSnapshotter snapshotter(config, spec, out_dir);
  const auto lock = LockOutputDir(out_dir, OutputKind::kSnapshot, "snapshot");
  // the episode flies in a process of its own and sends back what its frames draw: the
  // controller under test may crash, exit or never return there, and nothing is written
  const double limit =
      episode_timeout > 0.0 ? episode_timeout : DefaultEpisodeTimeout(config.episode.duration);
  const std::shared_ptr<const SnapshotRecording> flight =
      EpisodeSnapshotter::FlyInChild(config, spec, limit, "--episode-timeout");
  std::vector<std::string> command_line = {"deltabench", "snapshot"};
  command_line.insert(command_line.end(), args.begin(), args.end());
  WriteStartManifest(out_dir, OutputKind::kSnapshot, command_line);  // the kind first

  EpisodeResult result;
  result.status = snapshotter.WriteFrames(*flight, &result.reason);
  for (const std::string& p : snapshotter.written()) out << "wrote " << p << "\n";
  if (snapshotter.missing() > 0) {
    err << "warning: the episode ended (" << StatusName(result.status) << ": " << result.reason
        << ") before " << snapshotter.missing() << " of the requested times\n";
  }
  if (!snapshotter.written().empty()) out << snapshotter.Describe() << "\n";
  if (!video.empty() && !snapshotter.written().empty()) {
    const double rate = fps > 0.0 ? fps : 1.0 / every;
    AssembleVideo(out_dir, frame_prefix, rate, video);
    out << "wrote " << video << " (" << snapshotter.written().size() << " frames at "
        << FormatDouble(rate) << " fps)\n";
  }
  WriteKindManifest(out_dir, OutputKind::kSnapshot, command_line);  // the frames are whole
  return result.status == EpisodeStatus::kOk ? kExitOk : kExitFailure;
}

}  // namespace deltabench::bench
