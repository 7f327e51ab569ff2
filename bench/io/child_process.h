#pragma once

#include <functional>
#include <string>
#include <vector>

/// A process boundary for code the bench does not trust (a controller plug-in): the code
/// runs in a forked child, whose crash (a signal), exit (even exit(0)) or hang ends only
/// the child; the parent learns how it ended and turns it into an episode status or a
/// message. Every process that runs plug-in code is such a child (or a batch worker,
/// bench/montecarlo/worker_pool.h); the command's own process never does.
namespace deltabench::bench {

/// How a child ended.
struct ChildEnd {
  bool returned{false};   ///< the body returned and its whole result came back
  bool timed_out{false};  ///< it ran past its time limit and was killed (SIGKILL)
  int signal{0};          ///< the signal that killed it (not after a time-out), else 0
  int exit_status{-1};    ///< its exit status when it exited without a result, else -1
  /// Its signal is one that a process does not raise through a fault of its own code
  /// (SIGKILL, SIGTERM, ...: the OOM killer, a user, a scheduler).
  bool from_outside{false};
  std::string result;  ///< what the body returned (when `returned`)

  /// "was killed by signal 11 (Segmentation fault)", "exited with status 0 before it
  /// finished", "ran past its time limit of 2 s and was killed" ("" when it returned).
  [[nodiscard]] std::string Describe() const;
};

/// Whether a signal is one a process raises on itself through a fault of its code
/// (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS).
bool IsFaultSignal(int sig);

/// Runs `body` in a forked child and waits for it, at most `time_limit_s` seconds of wall
/// time (<= 0: no limit). The child is named `name` (as `ps` shows it, at most 15
/// characters), dies with the parent (PR_SET_PDEATHSIG), closes `close_in_child` and
/// leaves with _exit once `body` has returned (no atexit handlers, no flushing of the
/// parent's buffers). `body` must not throw (an exception ends the child: exit status 70).
/// Throws std::runtime_error when no process can be started.
ChildEnd RunInChild(const std::function<std::string()>& body, double time_limit_s,
                    const std::string& name, const std::vector<int>& close_in_child = {});

/// Whether this process is a disposable child that may run untrusted code itself (set in
/// the children of RunInChild and in batch workers through MarkProcessDisposable).
bool ProcessIsDisposable();
/// Marks this process as disposable (call right after a fork, in the child).
void MarkProcessDisposable();

}  // namespace deltabench::bench
