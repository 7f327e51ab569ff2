/*
 * A fault injector for the fault-injection suite, loaded with LD_PRELOAD into the
 * deltabench command: it makes the N-th write(), fsync() or rename() on a path matching a
 * pattern fail with an errno, or kills the process (SIGKILL) right before or right after
 * that call. Configured by the environment:
 *
 *   DBFAULT_OP      write | fsync | rename            the call to fail (required; rename
 *                                                     counts renameat2 too)
 *   DBFAULT_PATH    fnmatch pattern of the absolute   default "*" (every path); for write
 *                   path (rename: the destination)    and fsync the descriptor's path
 *   DBFAULT_NTH     N >= 1: the N-th matching call    0 (default): none, only counted
 *   DBFAULT_ACTION  an errno name (ENOSPC, EIO, EDQUOT, EROFS), kill (SIGKILL before the
 *                   call) or kill-after (SIGKILL once the call has returned); default ENOSPC
 *   DBFAULT_LOG     a file: one line "OP PATH" per matching call is appended to it
 *   DBFAULT_EXCLUDE fnmatch pattern of paths left alone (e.g. "* /cells/ *" without the
 *                   spaces: a sweep's batch cells, which the batch's cases cover)
 *
 * The tools the command runs (gnuplot, ffmpeg) inherit LD_PRELOAD but go straight to the C
 * library; the command (or a Python process embedding the bench) and what it forks are
 * touched.
 *
 * Calls are counted over the process and every process forked from it (a shared mapping
 * made at load), so that "the N-th" means the same call in every run of a deterministic
 * command. Nothing else is changed: every other call goes straight to the C library.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <fnmatch.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

static const char* g_op;
static const char* g_pattern = "*";
static long g_nth;
static int g_errno = ENOSPC;
static int g_kill; /* 1: before the call, 2: after it */
static const char* g_log;
static const char* g_exclude;
static long* g_count; /* shared with forked children */

static int ErrnoByName(const char* name) {
  static const struct {
    const char* name;
    int value;
  } known[] = {{"ENOSPC", ENOSPC}, {"EIO", EIO},       {"EDQUOT", EDQUOT},
               {"EROFS", EROFS},   {"EACCES", EACCES}, {"EFBIG", EFBIG}};
  for (size_t i = 0; i < sizeof known / sizeof known[0]; ++i) {
    if (strcmp(name, known[i].name) == 0) return known[i].value;
  }
  return ENOSPC;
}

extern char* program_invocation_short_name;

__attribute__((constructor)) static void Init(void) {
  /* the tools the command runs: their own writes are theirs (their failures are gnuplot's or
   * ffmpeg's messages), and their counts would restart at their exec */
  static const char* const tools[] = {"gnuplot", "ffmpeg", "ffprobe"};
  for (size_t i = 0; i < sizeof tools / sizeof tools[0]; ++i) {
    if (strcmp(program_invocation_short_name, tools[i]) == 0) return;
  }
  g_op = getenv("DBFAULT_OP");
  if (g_op == NULL) return;
  g_exclude = getenv("DBFAULT_EXCLUDE");
  const char* pattern = getenv("DBFAULT_PATH");
  if (pattern != NULL && pattern[0] != '\0') g_pattern = pattern;
  const char* nth = getenv("DBFAULT_NTH");
  g_nth = nth != NULL ? atol(nth) : 0;
  const char* action = getenv("DBFAULT_ACTION");
  if (action != NULL && strcmp(action, "kill") == 0) {
    g_kill = 1;
  } else if (action != NULL && strcmp(action, "kill-after") == 0) {
    g_kill = 2;
  } else if (action != NULL) {
    g_errno = ErrnoByName(action);
  }
  g_log = getenv("DBFAULT_LOG");
  void* shared =
      mmap(NULL, sizeof(long), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  g_count = shared == MAP_FAILED ? NULL : (long*)shared;
  if (g_count != NULL) *g_count = 0;
}

static void Log(const char* op, const char* path) {
  if (g_log == NULL) return;
  char line[4200];
  const int n = snprintf(line, sizeof line, "%s %s\n", op, path);
  const int fd = open(g_log, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
  if (fd < 0 || n <= 0) return;
  /* straight to the kernel: the shim's own write() would count itself */
  (void)syscall(SYS_write, fd, line, (size_t)(n < (int)sizeof line ? n : (int)sizeof line - 1));
  close(fd);
}

/* 0: go on, 1: fail this call with g_errno (SIGKILL before it is raised here) */
static int Hit(const char* op, const char* path) {
  if (g_op == NULL || strcmp(g_op, op) != 0 || path == NULL) return 0;
  if (fnmatch(g_pattern, path, 0) != 0) return 0;
  if (g_exclude != NULL && g_exclude[0] != '\0' && fnmatch(g_exclude, path, 0) == 0) return 0;
  Log(op, path);
  const long k = g_count != NULL ? __atomic_add_fetch(g_count, 1, __ATOMIC_SEQ_CST) : 0;
  if (g_nth <= 0 || k != g_nth) return 0;
  if (g_kill == 1) raise(SIGKILL);
  return g_kill == 2 ? 2 : 1;
}

static int FdPath(int fd, char* out, size_t size) {
  char link[64];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, out, size - 1);
  if (n < 0) return 0;
  out[n] = '\0';
  return 1;
}

ssize_t write(int fd, const void* buf, size_t count) {
  static ssize_t (*real)(int, const void*, size_t);
  if (real == NULL) real = (ssize_t(*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
  char path[4096];
  if (g_op != NULL && strcmp(g_op, "write") == 0 && FdPath(fd, path, sizeof path)) {
    const int hit = Hit("write", path);
    if (hit == 1) {
      errno = g_errno;
      return -1;
    }
    if (hit == 2) {
      const ssize_t r = real(fd, buf, count);
      raise(SIGKILL);
      return r;
    }
  }
  return real(fd, buf, count);
}

int fsync(int fd) {
  static int (*real)(int);
  if (real == NULL) real = (int (*)(int))dlsym(RTLD_NEXT, "fsync");
  char path[4096];
  if (g_op != NULL && strcmp(g_op, "fsync") == 0 && FdPath(fd, path, sizeof path)) {
    const int hit = Hit("fsync", path);
    if (hit == 1) {
      errno = g_errno;
      return -1;
    }
    if (hit == 2) {
      const int r = real(fd);
      raise(SIGKILL);
      return r;
    }
  }
  return real(fd);
}

int rename(const char* from, const char* to) {
  static int (*real)(const char*, const char*);
  if (real == NULL) real = (int (*)(const char*, const char*))dlsym(RTLD_NEXT, "rename");
  /* a relative destination as the absolute path a pattern is written against */
  char absolute[4096];
  const char* path = to;
  if (g_op != NULL && to != NULL && to[0] != '/' && getcwd(absolute, sizeof absolute) != NULL) {
    const size_t n = strlen(absolute);
    snprintf(absolute + n, sizeof absolute - n, "/%s", to);
    path = absolute;
  }
  const int hit = Hit("rename", path);
  if (hit == 1) {
    errno = g_errno;
    return -1;
  }
  const int r = real(from, to);
  if (hit == 2) raise(SIGKILL);
  return r;
}

/* renameat2 (the swap of a directory for another, RENAME_EXCHANGE) counts as a rename of
 * its destination; paths relative to a directory descriptor other than the working
 * directory are matched as given */
int renameat2(int from_dir, const char* from, int to_dir, const char* to, unsigned int flags) {
  static int (*real)(int, const char*, int, const char*, unsigned int);
  if (real == NULL) {
    real = (int (*)(int, const char*, int, const char*, unsigned int))dlsym(RTLD_NEXT, "renameat2");
  }
  char absolute[4096];
  const char* path = to;
  if (g_op != NULL && to != NULL && to[0] != '/' && to_dir == AT_FDCWD &&
      getcwd(absolute, sizeof absolute) != NULL) {
    const size_t n = strlen(absolute);
    snprintf(absolute + n, sizeof absolute - n, "/%s", to);
    path = absolute;
  }
  const int hit = Hit("rename", path);
  if (hit == 1) {
    errno = g_errno;
    return -1;
  }
  const int r = real(from_dir, from, to_dir, to, flags);
  if (hit == 2) raise(SIGKILL);
  return r;
}
