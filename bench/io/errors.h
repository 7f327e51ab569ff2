#pragma once

#include <stdexcept>
#include <string>

namespace deltabench::bench {

/// Bad user input: a config file, a `--set` override or a command-line argument. The
/// message names where (file:line or the option), the key, the value and what was
/// expected. The CLI turns it into exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Exit codes of the deltabench command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;     ///< ran, but an episode or check failed
inline constexpr int kExitBadInput = 2;    ///< bad config, option or argument

}  // namespace deltabench::bench
