#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace deltabench::bench {

/// Bad user input: a config file, a `--set` override or a command-line argument. The
/// message names where (file:line or the option), the key, the value and what was
/// expected. The CLI turns it into exit code 2. Errors of one key's value (the key table's)
/// also carry the key, the value and what the key accepts as fields, for programs that
/// embed the bench (the Python module); elsewhere they are empty.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  InputError(const std::string& message, std::string key, std::string value, std::string expected)
      : std::runtime_error(message),
        key_(std::move(key)),
        value_(std::move(value)),
        expected_(std::move(expected)) {}

  [[nodiscard]] const std::string& key() const { return key_; }            ///< "payload.mass"
  [[nodiscard]] const std::string& value() const { return value_; }        ///< as given, "-1"
  [[nodiscard]] const std::string& expected() const { return expected_; }  ///< "a number in [0, 5]"

 private:
  std::string key_;
  std::string value_;
  std::string expected_;
};

/// Exit codes of the deltabench command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;     ///< ran, but an episode or check failed
inline constexpr int kExitBadInput = 2;    ///< bad config, option or argument

}  // namespace deltabench::bench
