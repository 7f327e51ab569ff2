#include "bench/cli/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "bench/io/errors.h"

namespace deltabench::bench {
namespace {

// The lines, built before the handler is installed and kept until the handlers in place
// before are back (InterruptNotice's destructor). The handler reads only these and calls only
// write(2), getpid(2) and raise(3).
struct Notice {
  std::string sigint;
  std::string sigterm;
  pid_t pid{-1};
};
const Notice* volatile g_notice = nullptr;

extern "C" void OnInterruptNotice(int sig) {
  const int saved = errno;
  const Notice* notice = g_notice;
  if (notice != nullptr && ::getpid() == notice->pid) {
    const std::string& line = sig == SIGINT ? notice->sigint : notice->sigterm;
    const char* p = line.data();
    std::size_t left = line.size();
    while (left > 0) {
      const ssize_t n = ::write(STDERR_FILENO, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  errno = saved;
  // SA_RESETHAND made the action the default again; the signal is blocked while the handler
  // runs, so it ends the process as soon as the handler returns
  ::raise(sig);
}

bool PlainShellWord(const std::string& s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           std::strchr("_-./=:,+@%", c) != nullptr;
  });
}

}  // namespace

std::string ShellQuoted(const std::vector<std::string>& args) {
  std::string out;
  for (const std::string& a : args) {
    if (!out.empty()) out += ' ';
    if (PlainShellWord(a)) {
      out += a;
      continue;
    }
    out += '\'';
    for (const char c : a) {
      if (c == '\'') {
        out += "'\\''";
      } else {
        out += c;
      }
    }
    out += '\'';
  }
  return out;
}

std::string OptionValue(const std::vector<std::string>& args, const std::string& name) {
  const std::string flag = "--" + name;
  std::string value;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == flag && i + 1 < args.size()) {
      value = args[i + 1];
    } else if (args[i].rfind(flag + "=", 0) == 0) {
      value = args[i].substr(flag.size() + 1);
    }
  }
  return value;
}

struct InterruptNotice::State {
  Notice notice;
  const Notice* before{nullptr};
  struct sigaction previous[2]{};
  bool installed[2]{false, false};
};

InterruptNotice::InterruptNotice(const std::string& command, const std::vector<std::string>& args,
                                 const std::string& out_dir, bool resumable)
    : state_(new State) {
  const std::string head = "deltabench " + command + ": interrupted by ";
  std::string rest;
  if (out_dir.empty()) {
    rest = "; nothing was written (no --out)";
  } else if (resumable) {
    std::vector<std::string> again = {"deltabench", command};
    again.insert(again.end(), args.begin(), args.end());
    if (std::find(args.begin(), args.end(), "--resume") == args.end()) again.push_back("--resume");
    rest = "; " + out_dir + " holds what was finished, no file half-written; `" +
           ShellQuoted(again) + "` finishes it";
  } else {
    rest = "; no file in " + out_dir +
           " is half-written, but this run's files may be missing; the same command writes "
           "them again";
  }
  // a progress line may be on the terminal: start a line of our own
  const std::string start = ::isatty(STDERR_FILENO) ? "\n" : "";
  Notice& notice = state_->notice;
  notice.sigint = PrintableText(start + head + "SIGINT" + rest) + "\n";
  notice.sigterm = PrintableText(start + head + "SIGTERM" + rest) + "\n";
  notice.pid = ::getpid();
  state_->before = g_notice;
  g_notice = &notice;

  struct sigaction action {};
  action.sa_handler = OnInterruptNotice;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  const int signals[2] = {SIGINT, SIGTERM};
  for (int k = 0; k < 2; ++k) {
    if (::sigaction(signals[k], nullptr, &state_->previous[k]) != 0) continue;
    // a signal ignored from the start stays ignored (`nohup`, a shell's background job)
    if (state_->previous[k].sa_handler == SIG_IGN) continue;
    state_->installed[k] = ::sigaction(signals[k], &action, nullptr) == 0;
  }
}

InterruptNotice::~InterruptNotice() {
  const int signals[2] = {SIGINT, SIGTERM};
  for (int k = 0; k < 2; ++k) {
    if (state_->installed[k]) ::sigaction(signals[k], &state_->previous[k], nullptr);
  }
  g_notice = state_->before;
  delete state_;
}

const std::string& InterruptNotice::sigint_line() const { return state_->notice.sigint; }

}  // namespace deltabench::bench
