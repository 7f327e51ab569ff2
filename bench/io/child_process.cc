#include "bench/io/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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
    ::close(fds[0]);
    ChildMain(body, fds[1], parent, name, close_in_child);
  }
  ::close(fds[1]);

  using Clock = std::chrono::steady_clock;
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(time_limit_s > 0.0 ? time_limit_s : 0.0));
  ChildEnd end;
  std::string bytes;
  char chunk[65536];
  while (true) {
    int wait_ms = -1;
    if (time_limit_s > 0.0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) {
        end.timed_out = true;
        ::kill(pid, SIGKILL);
        break;
      }
      wait_ms = static_cast<int>(std::min<long long>(left.count() + 1, 1000));
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // end of file: the child has ended (or closed its end)
    bytes.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (true) {  // a child that closed its end but runs on is still held to the limit
    const pid_t done = ::waitpid(pid, &status, end.timed_out ? 0 : WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) break;
    if (done == 0 && time_limit_s > 0.0 && Clock::now() >= deadline) {
      end.timed_out = true;
      ::kill(pid, SIGKILL);
      continue;
    }
    if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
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
