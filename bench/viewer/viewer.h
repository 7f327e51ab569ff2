#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "bench/scenario/scenario_config.h"

namespace deltabench::viewer {

/// Options of `deltabench view`.
struct ViewerOptions {
  std::string config_path;               ///< for the window title and the saved header
  std::vector<std::string> sets;         ///< the --set overrides (saved header)
  std::string script_path;               ///< --script: events applied at their times
  std::string screenshot_path;           ///< --screenshot: PNG of the window at exit
  std::string save_events_path;          ///< --save-events: the session's event script
  std::string telemetry_path;            ///< --telemetry: CSV of the flight (as `run`)
  double exit_after{-1.0};               ///< s simulated; < 0: run until the window closes
  int width{1280};                       ///< px, window size
  int height{720};                       ///< px
};

/// Opens the viewer window (GLFW, OpenGL 3.3 core, Dear ImGui) and flies `config` live.
/// With a script and exit_after >= 0 the episode runs as fast as it can (no real-time
/// pacing) up to exit_after; without a script, in real time. An exit_after at or past
/// the episode's end lets the episode finish, so that the telemetry is complete. At exit writes the
/// screenshot and the event script when asked. Returns the exit code (0 ok, 1 the
/// episode failed). Throws bench::InputError when no window / GL 3.3 context can be
/// opened (message starts "deltabench view: cannot open a window") or for a bad script.
int RunViewer(const bench::ScenarioConfig& config, const ViewerOptions& options,
              std::ostream& out, std::ostream& err);

}  // namespace deltabench::viewer
