// deltabench view: the interactive viewer (bench/viewer, GLFW + Dear ImGui), when built.

#include <cstdio>
#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/scenario/scenario.h"
#include "bench/snapshot/snapshots.h"

#ifdef DELTABENCH_HAVE_VIEWER
#include "bench/viewer/viewer.h"
#endif

namespace deltabench::bench {

int ViewCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine cl("view");
  std::string config_path, script, screenshot, save_events, telemetry, size = "1280x720";
  std::vector<std::string> sets;
  double exit_after = -1.0;
  cl.options().add_options()("config", po::value(&config_path), "scenario file")(
      "set", po::value(&sets)->composing(), "override a key")(
      "script", po::value(&script), "event script: lines 'T NAME [k=v ...]' applied at T")(
      "screenshot", po::value(&screenshot), "write the window as PNG at exit")(
      "exit-after", po::value(&exit_after),
      "stop after S simulated seconds (as fast as possible when a --script is given)")(
      "save-events", po::value(&save_events), "write the session's event script at exit")(
      "telemetry", po::value(&telemetry), "write the flight's telemetry CSV (as `run`)")(
      "size", po::value(&size), "window size WIDTHxHEIGHT (default 1280x720)");
  cl.positional().add("config", 1);
  if (!cl.Parse(args, out,
                "view CONFIG [--set k=v ...] [--script FILE] [--screenshot out.png] "
                "[--exit-after S] [--save-events FILE] [--telemetry FILE] [--size WxH]",
                "Flies the episode live in a window: pause, step, speed, reset; change the wind,\n"
                "fire gusts, release / attach the payload, switch the controller while it flies.\n"
                "Every change is a timed event; --save-events writes them so that\n"
                "`deltabench run CONFIG --event \"LINE\" ...` replays the session exactly."))
    return kExitOk;
  if (config_path.empty()) cl.Fail("missing CONFIG");
  const ImageSize window = ParseImageSize(size, "--size");
  const ScenarioConfig config = LoadScenario(config_path, sets);
#ifndef DELTABENCH_HAVE_VIEWER
  (void)err;
  (void)exit_after;
  throw InputError(
      "deltabench view: this build has no viewer (needs libglfw3-dev and "
      "libimgui-dev, and the renderer's libepoxy-dev and libpng-dev, at build time)");
#else
  viewer::ViewerOptions options;
  options.config_path = config_path;
  options.sets = sets;
  options.script_path = script;
  options.screenshot_path = screenshot;
  options.save_events_path = save_events;
  options.telemetry_path = telemetry;
  options.exit_after = exit_after;
  options.width = window.width;
  options.height = window.height;
  return viewer::RunViewer(config, options, out, err);
#endif
}

}  // namespace deltabench::bench
