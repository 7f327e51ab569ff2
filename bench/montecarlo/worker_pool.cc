#include "bench/montecarlo/worker_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "bench/io/child_process.h"

namespace deltabench::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Worker {
  pid_t pid{-1};      // also the id of its process group
  int task_fd{-1};    // parent writes task lines
  int result_fd{-1};  // parent reads result lines (non-blocking; -1 after its end of file)
  std::string buffer;
  std::optional<BatchTask> in_flight;
  double started{0.0};    // of the task in flight, on the pool's WatchClock
  double limit_s{0.0};    // its time limit (<= 0: none)
  bool timed_out{false};  // killed by the watchdog
  bool ended{false};      // it has ended: it takes no more tasks
  bool reaped{false};     // waited for, its group ended and released
};

[[noreturn]] void WorkerMain(int task_fd, int result_fd, pid_t parent, const TaskRun& run) {
  // die with the parent (a killed batch leaves no orphan workers behind)
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);
  ::prctl(PR_SET_NAME, "db-worker");  // as ps shows it
  MarkProcessDisposable();            // it runs the controller under test itself
  ResetChildGroupsAfterFork();
  std::signal(SIGPIPE, SIG_DFL);
  std::string buffer;
  char chunk[256];
  while (true) {
    const std::size_t nl = buffer.find('\n');
    if (nl == std::string::npos) {
      const ssize_t n = ::read(task_fd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(0);  // no more tasks
      buffer.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    const std::string line = buffer.substr(0, nl);
    buffer.erase(0, nl + 1);
    BatchTask task;
    long long index = 0;
    if (std::sscanf(line.c_str(), "%zu %lld", &task.cell, &index) != 2) ::_exit(3);
    task.index = index;
    const std::string result = run(task);
    try {
      WriteAll(result_fd, result + "\n");
    } catch (const std::exception&) {
      ::_exit(4);
    }
  }
}

WorkerEnd DescribeExit(int status) {
  WorkerEnd end;
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::strsignal(sig);
    end.from_outside = !IsFaultSignal(sig);
    end.reason = "worker process killed by signal " + std::to_string(sig) + " (" +
                 (name ? name : "unknown") + ") during the episode";
    if (end.from_outside) end.reason += ", from outside (e.g. the out-of-memory killer)";
    return end;
  }
  if (WIFEXITED(status)) {
    end.reason = "worker process exited with status " + std::to_string(WEXITSTATUS(status)) +
                 " during the episode";
    return end;
  }
  end.reason = "worker process ended during the episode";
  return end;
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", s);
  return buf;
}

class Pool {
 public:
  Pool(const std::vector<BatchTask>& tasks, const WorkerPoolOptions& options, const TaskRun& run,
       const TaskRecord& record)
      : options_(options), run_(run), record_(record), tasks_(tasks) {}

  void Run() {
    total_ = static_cast<std::int64_t>(tasks_.size());
    start_ = Clock::now();
    for (int w = 0; w < std::max(1, options_.jobs) && Pending(); ++w) Spawn();
    while (Alive() > 0) {
      std::vector<pollfd> fds;
      std::vector<std::size_t> who;
      bool closed = false;  // a worker whose pipe has ended, not yet reaped
      for (std::size_t w = 0; w < workers_.size(); ++w) {
        if (workers_[w].reaped) continue;
        if (workers_[w].result_fd >= 0) {
          fds.push_back({workers_[w].result_fd, POLLIN, 0});
          who.push_back(w);
        } else {
          closed = true;
        }
      }
      const int wait_ms = closed ? 5 : static_cast<int>(WatchClock::kTick * 1000.0);
      const int ready = ::poll(fds.data(), fds.size(), wait_ms);
      if (ready < 0 && errno != EINTR) throw std::runtime_error("poll failed");
      for (std::size_t k = 0; ready > 0 && k < fds.size(); ++k) {
        if (fds[k].revents != 0) Service(who[k]);
      }
      Reap();
      Watchdog();
      Progress(false);
    }
    Progress(true);
  }

 private:
  bool Pending() const { return next_ < tasks_.size(); }

  // kills the workers whose task has run past its limit (their groups: what they forked
  // too); Reap gives the task its row
  void Watchdog() {
    const double now = clock_.Read();
    for (Worker& w : workers_) {
      if (w.reaped || !w.in_flight || w.timed_out || w.limit_s <= 0.0) continue;
      if (now - w.started <= w.limit_s) continue;
      w.timed_out = true;
      EndChildGroup(w.pid);
    }
  }

  std::size_t Alive() const {
    return static_cast<std::size_t>(
        std::count_if(workers_.begin(), workers_.end(), [](const Worker& w) { return !w.reaped; }));
  }

  void Spawn() {
    int task_pipe[2];
    int result_pipe[2];
    if (::pipe(task_pipe) != 0) throw std::runtime_error("pipe failed");
    if (::pipe(result_pipe) != 0) {
      ::close(task_pipe[0]);
      ::close(task_pipe[1]);
      throw std::runtime_error("pipe failed");
    }
    std::fflush(nullptr);
    const pid_t parent = ::getpid();
    const ForkHooks& hooks = options_.fork_hooks;
    if (hooks.before) hooks.before();
    const pid_t pid = ::fork();
    if (pid == 0) ::setpgid(0, 0);  // a group of its own, ended with it
    if (pid == 0 && hooks.child) hooks.child();
    if (pid != 0 && hooks.parent) hooks.parent();
    if (pid < 0) {
      for (int fd : {task_pipe[0], task_pipe[1], result_pipe[0], result_pipe[1]}) ::close(fd);
      throw std::runtime_error(std::string("cannot start a worker process: ") + std::strerror(errno));
    }
    if (pid == 0) {
      // the child keeps only its own two pipe ends
      for (const Worker& w : workers_) {
        if (w.task_fd >= 0) ::close(w.task_fd);
        if (w.result_fd >= 0) ::close(w.result_fd);
      }
      for (int fd : options_.parent_only_fds) {
        if (fd >= 0) ::close(fd);
      }
      ::close(task_pipe[1]);
      ::close(result_pipe[0]);
      WorkerMain(task_pipe[0], result_pipe[1], parent, run_);
    }
    ::setpgid(pid, pid);  // also here: the group exists before either process goes on
    AdoptChildGroup(pid);
    ::close(task_pipe[0]);
    ::close(result_pipe[1]);
    ::fcntl(task_pipe[1], F_SETFD, FD_CLOEXEC);
    ::fcntl(result_pipe[0], F_SETFD, FD_CLOEXEC);
    ::fcntl(result_pipe[0], F_SETFL, ::fcntl(result_pipe[0], F_GETFL) | O_NONBLOCK);
    Worker w;
    w.pid = pid;
    w.task_fd = task_pipe[1];
    w.result_fd = result_pipe[0];
    workers_.push_back(std::move(w));
    Feed(workers_.size() - 1);
  }

  // gives worker w its next task, or closes its task pipe when there is none
  void Feed(std::size_t w) {
    Worker& worker = workers_[w];
    if (worker.task_fd < 0) return;
    if (!Pending() || worker.ended) {
      ::close(worker.task_fd);
      worker.task_fd = -1;
      return;
    }
    const BatchTask t = tasks_[next_];
    try {
      WriteAll(worker.task_fd, std::to_string(t.cell) + " " + std::to_string(t.index) + "\n");
    } catch (const std::exception&) {
      // the worker is gone; the task stays pending and its EOF is handled in Service
      ::close(worker.task_fd);
      worker.task_fd = -1;
      return;
    }
    ++next_;
    worker.in_flight = t;
    worker.started = clock_.Read();
    worker.limit_s = options_.time_limit_s ? options_.time_limit_s(t) : 0.0;
  }

  // what worker w has sent: its result lines
  void Service(std::size_t w) {
    Worker& worker = workers_[w];
    char chunk[65536];
    while (worker.result_fd >= 0) {
      const ssize_t n = ::read(worker.result_fd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      if (n <= 0) {
        // its end of file: the worker is ending (Reap waits for it, under the watchdog:
        // a worker that closed its end may still run)
        ::close(worker.result_fd);
        worker.result_fd = -1;
        break;
      }
      worker.buffer.append(chunk, static_cast<std::size_t>(n));
    }
    std::size_t nl;
    while ((nl = workers_[w].buffer.find('\n')) != std::string::npos) {
      const std::string line = workers_[w].buffer.substr(0, nl);
      workers_[w].buffer.erase(0, nl + 1);
      if (workers_[w].in_flight) Record(*workers_[w].in_flight, line);
      workers_[w].in_flight.reset();
      // a worker the watchdog has killed (its row came in just before) takes no more
      if (!workers_[w].timed_out) Feed(w);
    }
  }

  // The workers that have ended: the end of their pipe is not waited for (a process a
  // plug-in forked may hold it), the worker itself is. Its group is ended (what it forked
  // goes with it), what it sent before it ended is read, and its task in flight, if any,
  // gets its row.
  void Reap() {
    for (std::size_t w = 0; w < workers_.size(); ++w) {
      if (workers_[w].reaped || !ChildHasEnded(workers_[w].pid)) continue;
      workers_[w].ended = true;
      EndChildGroup(workers_[w].pid);
      Service(w);
      Worker& worker = workers_[w];
      if (worker.result_fd >= 0) {
        ::close(worker.result_fd);
        worker.result_fd = -1;
      }
      if (worker.task_fd >= 0) {
        ::close(worker.task_fd);
        worker.task_fd = -1;
      }
      int status = 0;
      while (::waitpid(worker.pid, &status, 0) < 0 && errno == EINTR) {
      }
      ReleaseChildGroup(worker.pid);
      worker.reaped = true;
      if (worker.in_flight) {
        const BatchTask t = *worker.in_flight;
        worker.in_flight.reset();
        WorkerEnd how;
        if (worker.timed_out) {
          how.timed_out = true;
          how.reason = "the episode ran past its time limit of " + Seconds(worker.limit_s) +
                       " s (--episode-timeout); its worker was killed";
        } else {
          how = DescribeExit(status);
        }
        Record(t, options_.ended(t, how));
      }
      if (Pending()) Spawn();  // may move workers_: nothing of it is held here
    }
  }

  void Record(const BatchTask& t, const std::string& result) {
    record_(t, result);
    ++done_;
    if (options_.failed && options_.failed(result)) ++failed_;
  }

  void Progress(bool final) {
    if (options_.progress == nullptr || total_ == 0) return;
    const auto now = Clock::now();
    if (!final && now - last_progress_ < std::chrono::milliseconds(250)) return;
    last_progress_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
    char buf[200];
    if (final) {
      std::snprintf(buf, sizeof buf, "\r%lld/%lld episodes, %.2f episodes/s, %.1f s, %lld failed\x1b[K\n",
                    static_cast<long long>(done_), static_cast<long long>(total_), rate, elapsed,
                    static_cast<long long>(failed_));
    } else {
      const double eta = rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
      std::snprintf(buf, sizeof buf,
                    "\r%lld/%lld episodes (%.0f %%), %.2f episodes/s, ETA %d min %02d s, %lld failed\x1b[K",
                    static_cast<long long>(done_), static_cast<long long>(total_),
                    100.0 * static_cast<double>(done_) / static_cast<double>(total_), rate,
                    static_cast<int>(eta) / 60, static_cast<int>(eta) % 60,
                    static_cast<long long>(failed_));
    }
    *options_.progress << buf << std::flush;
  }

  const WorkerPoolOptions& options_;
  const TaskRun& run_;
  const TaskRecord& record_;
  const std::vector<BatchTask>& tasks_;
  std::size_t next_{0};  // the next task to hand out
  std::vector<Worker> workers_;
  WatchClock clock_;  // the tasks' time limits
  std::int64_t total_{0};
  std::int64_t done_{0};
  std::int64_t failed_{0};
  Clock::time_point start_;
  Clock::time_point last_progress_;
};

}  // namespace

void WriteAll(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("write: ") + std::strerror(errno));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void RunOnWorkers(const std::vector<BatchTask>& tasks, const WorkerPoolOptions& options,
                  const TaskRun& run, const TaskRecord& record) {
  // a worker that dies must not kill the parent with SIGPIPE
  struct sigaction ignore {};
  struct sigaction previous {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGPIPE, &ignore, &previous);
  try {
    Pool(tasks, options, run, record).Run();
  } catch (...) {
    ::sigaction(SIGPIPE, &previous, nullptr);
    throw;
  }
  ::sigaction(SIGPIPE, &previous, nullptr);
}

int AvailableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

}  // namespace deltabench::bench
