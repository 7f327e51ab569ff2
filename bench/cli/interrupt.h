#pragma once

#include <string>
#include <vector>

namespace deltabench::bench {

/// What an interrupted command says. While an InterruptNotice lives, SIGINT (Ctrl-C) and
/// SIGTERM (a scheduler's, a user's kill) end the command as before (killed by that signal:
/// exit status 130 or 143 in a shell), after one line on stderr naming the output directory
/// and what is in it: for a command that resumes (`resumable`), the `--resume` command that
/// finishes it ("deltabench batch: interrupted by SIGINT; out/b holds what was finished, no
/// file half-written; `deltabench batch CONFIG ... --out out/b --resume` finishes it"); for
/// `run`, that no file is half-written and the same command writes the run again.
///
/// The line is built here, before any signal can come; the handler only write(2)s it and
/// raises the signal again with its default action (async-signal-safe), and only in this
/// process: the worker processes forked later inherit the handler but stay silent. A signal
/// ignored when the notice is made (`nohup`, a background job) stays ignored; the handlers
/// in place before (a Python interpreter's, for `python3 -m deltabench`) are restored when
/// the notice ends. `args` are the command's arguments after its name; `out_dir` is ""
/// without --out.
class InterruptNotice {
 public:
  InterruptNotice(const std::string& command, const std::vector<std::string>& args,
                  const std::string& out_dir, bool resumable);
  ~InterruptNotice();
  InterruptNotice(const InterruptNotice&) = delete;
  InterruptNotice& operator=(const InterruptNotice&) = delete;

  /// The line SIGINT prints (with its newline).
  [[nodiscard]] const std::string& sigint_line() const;

 private:
  struct State;
  State* state_;
};

/// The arguments as a shell reads them back: each one that holds anything but letters,
/// digits and `_-./=:,+@%` in single quotes ("a b" -> 'a b', "it's" -> 'it'\''s').
std::string ShellQuoted(const std::vector<std::string>& args);

/// The value of option `--NAME` in `args` ("--out DIR" or "--out=DIR", the last one given),
/// "" when it is not given.
std::string OptionValue(const std::vector<std::string>& args, const std::string& name);

}  // namespace deltabench::bench
