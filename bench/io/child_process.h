#pragma once

#include <sys/types.h>

#include <chrono>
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

/// The clock of the time limits of children (RunInChild, the batch's watchdog): wall time
/// during which the watching process itself was running. Its owner reads it at least every
/// kTick seconds; a reading more than kGap after the one before means that the process was
/// not running in between (stopped by SIGSTOP or SIGTSTP, a scheduler's suspend, the
/// machine asleep), and only kTick of that gap counts. Why wall time and not the child's
/// CPU time: a controller that never returns while it sleeps (a wait on a lock, a sleep
/// in dbc_update) uses no CPU and must still be stopped; why the watcher's own gaps: a
/// stop of the whole job stops the watcher too, and a stop of the command (Ctrl-Z)
/// stops its children with it (ChildGroups), so the time the children were stopped is
/// the time the watcher did not run. A child stopped alone (its own SIGSTOP, SIGTTOU)
/// keeps counting: the limit still ends it.
class WatchClock {
 public:
  static constexpr double kTick = 0.25;  ///< s, the longest wait between readings
  static constexpr double kGap = 1.0;    ///< s, a longer gap is time the watcher was stopped
  WatchClock();
  /// Seconds counted since construction (monotone).
  double Read();

 private:
  std::chrono::steady_clock::time_point last_;
  double counted_{0.0};
};

/// The process groups of this process's children that run untrusted code (RunInChild's
/// child, the batch's workers): each child makes itself the leader of a group of its own
/// (setpgid, in the child and in the parent, whichever runs first), so that what it
/// forks can be ended with it (EndChildGroup). While a group is registered, this process
/// forwards to them what a terminal sends its own group only: SIGINT, SIGTERM, SIGHUP and
/// SIGQUIT end every registered group (SIGKILL) and then take their earlier course (the
/// handler installed before, or the default action: the command ends by the signal as
/// before); SIGTSTP (Ctrl-Z) stops them (SIGSTOP) and this process, and continues them
/// when this process is continued. A signal this process ignores is left ignored. Call
/// from one thread at a time (not from a signal handler).
void AdoptChildGroup(pid_t pgid);
/// Forgets a group adopted with AdoptChildGroup (after EndChildGroup and the reaping of its
/// leader).
void ReleaseChildGroup(pid_t pgid);
/// In a child right after fork(): forgets the parent's groups and puts back the handlers
/// AdoptChildGroup installed (the child's own signals take their course).
void ResetChildGroupsAfterFork();
/// Kills the group `pgid` and its leader (SIGKILL): the child and whatever it forked.
void EndChildGroup(pid_t pgid);

/// Whether the child `pid` has ended (without reaping it: its pid, and so its group's id,
/// stays taken until waitpid).
bool ChildHasEnded(pid_t pid);

/// Runs `body` in a forked child and waits for it, at most `time_limit_s` seconds
/// (<= 0: no limit) counted on a WatchClock. The child is named `name` (as `ps` shows it,
/// at most 15 characters), leads a process group of its own (AdoptChildGroup), dies with
/// the parent (PR_SET_PDEATHSIG), closes `close_in_child` and leaves with _exit once
/// `body` has returned (no atexit handlers, no flushing of the parent's buffers). The
/// parent waits for the child itself, not for the end of its pipe (which a process the
/// child forked may hold), and ends the child's group once the child has ended or run
/// past its limit. `body` must not throw (an exception ends the child: exit status 70).
/// Throws std::runtime_error when no process can be started.
ChildEnd RunInChild(const std::function<std::string()>& body, double time_limit_s,
                    const std::string& name, const std::vector<int>& close_in_child = {});

/// Whether this process is a disposable child that may run untrusted code itself (set in
/// the children of RunInChild and in batch workers through MarkProcessDisposable).
bool ProcessIsDisposable();
/// Marks this process as disposable (call right after a fork, in the child).
void MarkProcessDisposable();

}  // namespace deltabench::bench
