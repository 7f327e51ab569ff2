#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace deltabench::bench {

/// The `deltabench` command: dispatches to a subcommand. Returns the process exit code
/// (0 ok, 1 an episode or check failed, 2 bad input). Never throws.
int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace deltabench::bench
