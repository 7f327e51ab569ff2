/*
 * Deliberately broken controller plug-ins for tests/plugin_test.cc, one per compile
 * definition:
 *   BROKEN_MISSING_UPDATE  no dbc_update
 *   BROKEN_ABI_VERSION     dbc_abi_version returns 999
 *   BROKEN_NAN             a NaN thrust from t >= 1 s
 *   BROKEN_ERROR           dbc_update returns 3 with a message from t >= 0.5 s
 *   BROKEN_LOOP            dbc_update never returns from t >= 0.5 s; with the environment
 *                          variable DELTABENCH_TEST_HOLD set, only while that file exists
 *   BROKEN_SEGV            dbc_update dereferences a null pointer at t >= 0.5 s (SIGSEGV)
 *   BROKEN_EXIT            dbc_update calls exit(0) at t >= 0.5 s
 *   BROKEN_ABORT           dbc_update calls abort() at t >= 0.5 s (SIGABRT)
 *   BROKEN_CREATE_SEGV     dbc_create dereferences a null pointer (SIGSEGV at load)
 *   BROKEN_CREATE_LOOP     dbc_create never returns (a hang at load)
 *   BROKEN_CTOR_EXIT       a library constructor calls exit(0) (at dlopen)
 * and those that behave at the first call and fault from the second on (the calls counted
 * across processes in the file DELTABENCH_TEST_COUNT names, one byte a call; without it,
 * in the process), so that a check in one process passes and the next call faults:
 *   BROKEN_LATE_CREATE_SEGV  dbc_create dereferences a null pointer
 *   BROKEN_LATE_CREATE_EXIT  dbc_create calls exit(0)
 *   BROKEN_LATE_CREATE_LOOP  dbc_create never returns
 *   BROKEN_LATE_CTOR_EXIT    a library constructor calls exit(0)
 * and those that change the process around them:
 *   BROKEN_CREATE_CHDIR    dbc_create changes the working directory (to the directory
 *                          DELTABENCH_TEST_CHDIR names, else "/")
 *   BROKEN_FORK_SLEEP      dbc_create forks a child that sleeps for 10 minutes holding
 *                          every descriptor of the process (its pid appended as a line to
 *                          the file DELTABENCH_TEST_PIDS names); dbc_update holds from
 *                          t >= 0.5 s while the file DELTABENCH_TEST_HOLD names exists
 * Otherwise a hover-thrust controller (level attitude, arm still).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#if defined(BROKEN_LOOP) || defined(BROKEN_CREATE_LOOP) || defined(BROKEN_LATE_CREATE_LOOP) || \
    defined(BROKEN_CREATE_CHDIR) || defined(BROKEN_FORK_SLEEP)
#include <time.h>
#include <unistd.h>
#endif
#if defined(BROKEN_LATE_CREATE_SEGV) || defined(BROKEN_LATE_CREATE_EXIT) || \
    defined(BROKEN_LATE_CREATE_LOOP) || defined(BROKEN_LATE_CTOR_EXIT)
#define BROKEN_LATE 1
#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#endif
#ifdef BROKEN_FORK_SLEEP
#include <string.h>
#endif

#include "control/plugin_abi.h"

typedef struct {
  double hover_thrust;
} broken;

#ifdef BROKEN_CTOR_EXIT
__attribute__((constructor)) static void broken_constructor(void) { exit(0); }
#endif

#ifdef BROKEN_LATE
/* the number of this call (1 for the first), counted across processes when
   DELTABENCH_TEST_COUNT names a file */
static long broken_call_number(void) {
  static long local = 0;
  const char* path = getenv("DELTABENCH_TEST_COUNT");
  struct stat st;
  int fd;
  if (path == NULL) return ++local;
  fd = open(path, O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) return ++local;
  if (write(fd, "x", 1) != 1 || fstat(fd, &st) != 0) st.st_size = 1;
  close(fd);
  return (long)st.st_size;
}
#endif

#ifdef BROKEN_LATE_CTOR_EXIT
__attribute__((constructor)) static void broken_late_constructor(void) {
  if (broken_call_number() >= 2) exit(0);
}
#endif

DBC_EXPORT uint32_t dbc_abi_version(void) {
#ifdef BROKEN_ABI_VERSION
  return 999;
#else
  return DELTABENCH_CONTROLLER_ABI_VERSION;
#endif
}

DBC_EXPORT void* dbc_create(const dbc_kv* config, size_t n, char* error, size_t error_size) {
  broken* b = (broken*)calloc(1, sizeof *b);
  (void)config;
  (void)n;
#ifdef BROKEN_CREATE_SEGV
  {
    volatile int* volatile nowhere = NULL;
    b->hover_thrust = *nowhere;
  }
#endif
#ifdef BROKEN_CREATE_LOOP
  for (;;) {
    const struct timespec nap = {0, 1000000};
    nanosleep(&nap, NULL);
  }
#endif
#if defined(BROKEN_LATE_CREATE_SEGV) || defined(BROKEN_LATE_CREATE_EXIT) || \
    defined(BROKEN_LATE_CREATE_LOOP)
  if (broken_call_number() >= 2) {
#ifdef BROKEN_LATE_CREATE_SEGV
    volatile int* volatile nowhere = NULL;
    b->hover_thrust = *nowhere;
#endif
#ifdef BROKEN_LATE_CREATE_EXIT
    exit(0);
#endif
#ifdef BROKEN_LATE_CREATE_LOOP
    for (;;) {
      const struct timespec nap = {0, 1000000};
      nanosleep(&nap, NULL);
    }
#endif
  }
#endif
#ifdef BROKEN_CREATE_CHDIR
  {
    const char* where = getenv("DELTABENCH_TEST_CHDIR");
    if (chdir(where != NULL ? where : "/") != 0) {
      snprintf(error, error_size, "chdir failed");
      free(b);
      return NULL;
    }
  }
#endif
#ifdef BROKEN_FORK_SLEEP
  {
    const pid_t child = fork();
    if (child == 0) {
      const struct timespec nap = {600, 0};
      nanosleep(&nap, NULL);
      _exit(0);
    }
    if (child > 0) {
      const char* pids = getenv("DELTABENCH_TEST_PIDS");
      FILE* f = pids != NULL ? fopen(pids, "a") : NULL;
      if (f != NULL) {
        fprintf(f, "%ld\n", (long)child);
        fclose(f);
      }
    }
  }
#endif
  if (b == NULL) {
    snprintf(error, error_size, "out of memory");
    return NULL;
  }
  b->hover_thrust = 1.582 * 9.81;
  return b;
}

DBC_EXPORT void dbc_reset(void* controller) { (void)controller; }

#ifndef BROKEN_MISSING_UPDATE
DBC_EXPORT int dbc_update(void* controller, const dbc_observation* o, const dbc_reference* r,
                          dbc_command* cmd, char* error, size_t error_size) {
  const broken* b = (const broken*)controller;
  (void)r;
  (void)error;
  (void)error_size;
  cmd->thrust = b->hover_thrust;
#ifdef BROKEN_NAN
  if (o->t >= 1.0) cmd->thrust = nan("");
#endif
#ifdef BROKEN_ERROR
  if (o->t >= 0.5) {
    snprintf(error, error_size, "estimator diverged (test)");
    return 3;
  }
#endif
#ifdef BROKEN_FORK_SLEEP
  if (o->t >= 0.5) {
    const char* hold = getenv("DELTABENCH_TEST_HOLD");
    while (hold != NULL && access(hold, F_OK) == 0) {
      const struct timespec nap = {0, 1000000};
      nanosleep(&nap, NULL);
    }
  }
#endif
#ifdef BROKEN_LOOP
  if (o->t >= 0.5) {
    const char* hold = getenv("DELTABENCH_TEST_HOLD");
    volatile unsigned long spins = 0;
    while (hold == NULL || access(hold, F_OK) == 0) {
      ++spins;
      if (hold != NULL) {
        const struct timespec nap = {0, 1000000};
        nanosleep(&nap, NULL);
      }
    }
  }
#endif
#ifdef BROKEN_SEGV
  if (o->t >= 0.5) {
    volatile int* volatile nowhere = NULL;
    cmd->thrust = *nowhere;
  }
#endif
#ifdef BROKEN_EXIT
  if (o->t >= 0.5) exit(0);
#endif
#ifdef BROKEN_ABORT
  if (o->t >= 0.5) abort();
#endif
  (void)o;
  return 0;
}
#endif

DBC_EXPORT void dbc_destroy(void* controller) { free(controller); }
