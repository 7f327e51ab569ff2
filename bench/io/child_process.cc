#include "bench/io/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace deltabench::bench {
namespace {

bool g_disposable = false;

// ---------------------------------------------------------------- the children's groups

// the registered groups (0: a free slot), read by the signal handlers
constexpr std::size_t kMaxGroups = 8192;
std::atomic<pid_t> g_groups[kMaxGroups];
std::size_t g_group_count = 0;  // registered groups (not touched by the handlers)

// the signals that end the groups, and what this process did with them before
constexpr int kEndSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
constexpr std::size_t kEndCount = sizeof kEndSignals / sizeof kEndSignals[0];
struct sigaction g_previous_end[kEndCount];
bool g_installed_end[kEndCount] = {};
struct sigaction g_previous_tstp;
bool g_installed_tstp = false;

void SignalGroups(int sig) {
  for (std::atomic<pid_t>& slot : g_groups) {
    const pid_t g = slot.load(std::memory_order_relaxed);
    if (g > 0) ::kill(-g, sig);
  }
}

void UnblockAndRaise(int sig) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);
}

// SIGINT, SIGTERM, SIGHUP, SIGQUIT: the groups end, then the signal takes its earlier course
void OnEndSignal(int sig, siginfo_t* info, void* context) {
  const int saved = errno;
  SignalGroups(SIGKILL);
  std::size_t k = 0;
  while (k < kEndCount && kEndSignals[k] != sig) ++k;
  if (k < kEndCount) {
    const struct sigaction& before = g_previous_end[k];
    if ((before.sa_flags & SA_RESETHAND) != 0 && before.sa_handler != SIG_DFL &&
        before.sa_handler != SIG_IGN) {
      // a one-shot handler (the command's interrupt notice, which raises the signal again
      // to end by it): put it back and let the kernel deliver the signal to it with its own
      // flags, as it would have; called from here, its raise would come back to this handler
      ::sigaction(sig, &before, nullptr);
      UnblockAndRaise(sig);
    } else if ((before.sa_flags & SA_SIGINFO) != 0) {
      before.sa_sigaction(sig, info, context);
    } else if (before.sa_handler == SIG_DFL) {
      struct sigaction dfl {};
      dfl.sa_handler = SIG_DFL;
      sigemptyset(&dfl.sa_mask);
      ::sigaction(sig, &dfl, nullptr);
      UnblockAndRaise(sig);  // ends this process as the signal would have
    } else if (before.sa_handler != SIG_IGN) {
      before.sa_handler(sig);
    }
  }
  errno = saved;
}

void InstallStopHandler();

// SIGTSTP (Ctrl-Z): the groups stop with this process and go on with it
void OnStopSignal(int) {
  const int saved = errno;
  SignalGroups(SIGSTOP);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(SIGTSTP, &dfl, nullptr);
  UnblockAndRaise(SIGTSTP);  // stops here until SIGCONT (discarded in an orphaned group)
  InstallStopHandler();
  SignalGroups(SIGCONT);
  errno = saved;
}

void InstallStopHandler() {
  struct sigaction stop {};
  stop.sa_handler = OnStopSignal;
  sigemptyset(&stop.sa_mask);
  stop.sa_flags = SA_RESTART;
  ::sigaction(SIGTSTP, &stop, nullptr);
}

void InstallGroupHandlers() {
  for (std::size_t k = 0; k < kEndCount; ++k) {
    struct sigaction before {};
    ::sigaction(kEndSignals[k], nullptr, &before);
    // a signal this process ignores (nohup, a background job) stays ignored
    if ((before.sa_flags & SA_SIGINFO) == 0 && before.sa_handler == SIG_IGN) continue;
    g_previous_end[k] = before;
    struct sigaction end {};
    end.sa_sigaction = OnEndSignal;
    sigemptyset(&end.sa_mask);
    end.sa_flags = SA_SIGINFO | SA_RESTART;
    ::sigaction(kEndSignals[k], &end, nullptr);
    g_installed_end[k] = true;
  }
  struct sigaction before {};
  ::sigaction(SIGTSTP, nullptr, &before);
  if ((before.sa_flags & SA_SIGINFO) == 0 && before.sa_handler == SIG_DFL) {
    g_previous_tstp = before;
    InstallStopHandler();
    g_installed_tstp = true;
  }
}

void RestoreGroupHandlers() {
  for (std::size_t k = 0; k < kEndCount; ++k) {
    if (g_installed_end[k]) ::sigaction(kEndSignals[k], &g_previous_end[k], nullptr);
    g_installed_end[k] = false;
  }
  if (g_installed_tstp) ::sigaction(SIGTSTP, &g_previous_tstp, nullptr);
  g_installed_tstp = false;
}

}  // namespace

void ResetChildGroupsAfterFork() {
  RestoreGroupHandlers();
  for (std::atomic<pid_t>& slot : g_groups) slot.store(0, std::memory_order_relaxed);
  g_group_count = 0;
}

namespace {

// reads what is in the pipe now (non-blocking); false at its end of file
bool Drain(int fd, std::string* bytes) {
  char chunk[65536];
  while (true) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n > 0) {
      bytes->append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    // EAGAIN: open, nothing more now; 0 or an error: its end
    return n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK);
  }
}

void WriteAllOrExit(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::_exit(71);
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

[[noreturn]] void ChildMain(const std::function<std::string()>& body, int fd, pid_t parent,
                            const std::string& name, const std::vector<int>& close_in_child) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);
  ::prctl(PR_SET_NAME, name.substr(0, 15).c_str());
  ResetChildGroupsAfterFork();
  std::signal(SIGPIPE, SIG_DFL);
  for (const int other : close_in_child) ::close(other);
  MarkProcessDisposable();
  std::string result;
  try {
    result = body();
  } catch (...) {
    ::_exit(70);
  }
  // what the code wrote on stdout and stderr through the C and C++ streams (the parent's
  // were flushed before the fork: these are the child's own)
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  // the length first: a result cut short (a kill while writing) is not a result
  const std::uint64_t size = result.size();
  WriteAllOrExit(fd, reinterpret_cast<const char*>(&size), sizeof size);
  WriteAllOrExit(fd, result.data(), result.size());
  ::close(fd);
  ::_exit(0);
}

}  // namespace

bool IsFaultSignal(int sig) {
  return sig == SIGSEGV || sig == SIGBUS || sig == SIGFPE || sig == SIGILL || sig == SIGABRT ||
         sig == SIGTRAP || sig == SIGSYS;
}

bool ProcessIsDisposable() { return g_disposable; }
void MarkProcessDisposable() { g_disposable = true; }

std::string ChildEnd::Describe() const {
  if (returned) return "";
  if (timed_out) return "ran past its time limit and was killed";
  if (signal != 0) {
    const char* what = ::strsignal(signal);
    return "was killed by signal " + std::to_string(signal) + " (" + (what ? what : "unknown") +
           ")" + (from_outside ? ", from outside (e.g. the out-of-memory killer)" : "");
  }
  if (exit_status >= 0) {
    return "exited with status " + std::to_string(exit_status) + " before it finished";
  }
  return "ended before it finished";
}

WatchClock::WatchClock() : last_(std::chrono::steady_clock::now()) {}

double WatchClock::Read() {
  const auto now = std::chrono::steady_clock::now();
  const double gap = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  counted_ += gap > kGap ? kTick : gap;
  return counted_;
}

void AdoptChildGroup(pid_t pgid) {
  if (pgid <= 0) return;
  for (std::atomic<pid_t>& slot : g_groups) {
    pid_t free = 0;
    if (slot.compare_exchange_strong(free, pgid)) {
      if (g_group_count++ == 0) InstallGroupHandlers();
      return;
    }
  }
  // no slot left: the child still dies with this process (PR_SET_PDEATHSIG)
}

void ReleaseChildGroup(pid_t pgid) {
  if (pgid <= 0) return;
  for (std::atomic<pid_t>& slot : g_groups) {
    pid_t mine = pgid;
    if (slot.compare_exchange_strong(mine, 0)) {
      if (--g_group_count == 0) RestoreGroupHandlers();
      return;
    }
  }
}

void EndChildGroup(pid_t pgid) {
  if (pgid <= 0) return;
  ::kill(-pgid, SIGKILL);
  ::kill(pgid, SIGKILL);  // its leader, should its setpgid not have happened yet
}

bool ChildHasEnded(pid_t pid) {
  siginfo_t info{};
  while (true) {
    const int rc = ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT);
    if (rc == 0) return info.si_pid == pid;
    if (errno != EINTR) return true;  // no such child: nothing to wait for
  }
}

ChildEnd RunInChild(const std::function<std::string()>& body, double time_limit_s,
                    const std::string& name, const std::vector<int>& close_in_child) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);  // nothing buffered twice
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("cannot start a process: ") + std::strerror(error));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::close(fds[0]);
    ChildMain(body, fds[1], parent, name, close_in_child);
  }
  ::setpgid(pid, pid);  // also here: the group exists before either process goes on
  AdoptChildGroup(pid);
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);

  WatchClock clock;
  ChildEnd end;
  std::string bytes;
  bool open = true;
  while (true) {
    // the pipe while it is open; once it is closed, the child is ending: look again soon
    pollfd p{fds[0], POLLIN, 0};
    const int wait_ms = open ? static_cast<int>(WatchClock::kTick * 1000.0) : 5;
    if (::poll(&p, open ? 1 : 0, wait_ms) > 0) open = Drain(fds[0], &bytes);
    // the child itself, not the end of its pipe: a process it forked may hold the pipe
    if (ChildHasEnded(pid)) break;
    if (time_limit_s > 0.0 && clock.Read() > time_limit_s) {
      end.timed_out = true;
      break;
    }
  }
  // what it forked goes with it (and the child itself, past its limit); then what it sent
  EndChildGroup(pid);
  if (open && !end.timed_out) (void)Drain(fds[0], &bytes);
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ReleaseChildGroup(pid);
  std::uint64_t size = 0;
  if (!end.timed_out && bytes.size() >= sizeof size) {
    std::memcpy(&size, bytes.data(), sizeof size);
    if (bytes.size() - sizeof size == size) {
      end.returned = true;
      end.result = bytes.substr(sizeof size);
      return end;
    }
  }
  if (end.timed_out) return end;
  if (WIFSIGNALED(status)) {
    end.signal = WTERMSIG(status);
    end.from_outside = !IsFaultSignal(end.signal);
  } else if (WIFEXITED(status)) {
    end.exit_status = WEXITSTATUS(status);
  }
  return end;
}

}  // namespace deltabench::bench
