#pragma once

#include <string>
#include <vector>

/// Running an external tool (gnuplot, ffmpeg) quietly and reading what it complained about.
namespace deltabench::bench {

/// The first executable `name` in the directories of $PATH (/usr/bin:/bin when unset), or
/// "" when there is none.
std::string FindOnPath(const std::string& name);

struct ToolRun {
  bool started{false};  ///< the program could be started
  bool ok{false};       ///< it exited with status 0
  std::string log;      ///< what it wrote on stderr
};

/// Runs argv[0] (a path) with `argv`, stdin and stdout on /dev/null, stderr into
/// `log_path` (removed afterwards, its text returned), and waits for it.
ToolRun RunTool(const std::vector<std::string>& argv, const std::string& log_path);

}  // namespace deltabench::bench
