#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/utf8.h"

namespace deltabench::bench {

/// `text` with the bytes a terminal or a C string would hide or cut shown escaped: NUL as
/// "\0", the other control characters but tab and line feed as "\xhh", and every byte that
/// is not part of a UTF-8 character as "\xhh" too (common/utf8.h), so that a message is
/// always UTF-8 text. Messages quote what the user wrote (a config line, a value), which may
/// hold any byte.
inline std::string PrintableText(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = Utf8CharLength(text, i);
    const auto u = static_cast<unsigned char>(text[i]);
    if (n > 1) {
      out.append(text, i, n);
      i += n;
      continue;
    }
    if (u == 0) {
      out += "\\0";
    } else if (n == 0 || (u < 0x20 && u != '\n' && u != '\t') || u == 0x7f) {
      out += EscapedByte(u);
    } else {
      out += text[i];
    }
    ++i;
  }
  return out;
}

/// Bad user input: a config file, a `--set` override or a command-line argument. The
/// message names where (file:line or the option), the key, the value and what was
/// expected; control bytes in it are shown escaped (PrintableText). The CLI turns it into
/// exit code 2. Errors of one key's value (the key table's) also carry the key, the value
/// and what the key accepts as fields, for programs that embed the bench (the Python
/// module); an analysis's error of one of its options carries the option's field as the
/// key, its message starting with it ("budget ...": the CLI names it by its flag,
/// bench/studies/design_run.h OptionError); elsewhere they are empty.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(PrintableText(what)) {}
  explicit InputError(const char* what) : InputError(std::string(what)) {}
  InputError(const std::string& message, std::string key, std::string value, std::string expected)
      : std::runtime_error(PrintableText(message)),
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

/// The machine could not store an output: a write, fsync, close or rename failed (disk
/// full, quota, I/O error, read-only file system). The message names the file and the
/// system's reason; nothing was left under the file's name. The CLI turns it into exit
/// code 1.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Exit codes of the deltabench command.
inline constexpr int kExitOk = 0;
/// Ran, but an episode or a check failed, or the machine failed (an output that could not
/// be written, an episode past its time limit in `run`, episodes of a batch lost to the
/// machine: finish those with --resume).
inline constexpr int kExitFailure = 1;
/// Bad config, option or argument, or an output directory that is in use or of another
/// kind; nothing was written.
inline constexpr int kExitBadInput = 2;

}  // namespace deltabench::bench
