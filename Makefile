# Thin wrapper around CMake presets. `make demo` and `make test` do all the set-up.
SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
PRESET ?= release
BUILD_DIR := build/$(PRESET)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_QUIET := -DCMAKE_RULE_MESSAGES=OFF
# WERROR=1: compiler warnings in the project's own code are errors (what CI builds with)
ifeq ($(WERROR),1)
CMAKE_QUIET += -DDELTABENCH_WERROR=ON
endif

.PHONY: all deps configure build demo test test-asan test-tsan fuzz mutants bench images package install format clean

# PYTHON=/path/to/python: build the Python module for that interpreter (Debian's
# /usr/bin/python3 by default; a virtual environment made with --system-site-packages, say);
# a build directory configured for another one is configured again for it
ifeq ($(origin PYTHON),command line)
PYTHON_EXE := $(shell p=$$(command -v "$(PYTHON)") && echo "$$(cd "$$(dirname "$$p")" && pwd)/$$(basename "$$p")")
ifeq ($(PYTHON_EXE),)
$(error PYTHON=$(PYTHON): no such interpreter)
endif
CMAKE_PYTHON := -DPython3_EXECUTABLE=$(PYTHON_EXE)
endif

all: build

deps:
	@scripts/install-deps

$(BUILD_DIR)/CMakeCache.txt: | deps
	@cmake --preset $(PRESET) $(CMAKE_QUIET) $(CMAKE_PYTHON) >/dev/null

configure: deps $(BUILD_DIR)/CMakeCache.txt
ifdef CMAKE_PYTHON
	@if [ "$$(sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' $(BUILD_DIR)/CMakeCache.txt)" != "$(PYTHON_EXE)" ]; then \
	  cmake -S . -B $(BUILD_DIR) $(CMAKE_QUIET) $(CMAKE_PYTHON) >/dev/null; fi
endif

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) -- --no-print-directory | { grep -Ev '^(\[|Consolidate|Built target)' || true; }
	@test -x $(BUILD_DIR)/bench/deltabench

demo: build
	@$(BUILD_DIR)/bench/deltabench demo

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

# unit and physics tests of the core modules under AddressSanitizer + UBSan (builds only those)
test-asan: deps
	@test -f build/asan-ubsan/CMakeCache.txt || cmake --preset asan-ubsan $(CMAKE_QUIET) >/dev/null
	@cmake --build build/asan-ubsan -j $(JOBS) --target unit_physics_tests -- --no-print-directory | { grep -Ev '^(\[|Consolidate|Built target)' || true; }
	@cd build/asan-ubsan && ctest --output-on-failure -j $(JOBS) -L 'unit|physics'

# the threads under ThreadSanitizer: the robustness room (falsify's search threads, in
# studies_test and through the command in cli_analysis_test) and the batch engine (its worker
# pool and shards in cli_batch_test, randomisation in montecarlo_randomize_test); builds only
# those. Each executable runs whole (ctest would start one process per test), and any report
# fails it (halt_on_error); handle_segv=0 lets the batch tests' deliberately crashed worker
# die by its signal (ThreadSanitizer would catch it and exit 66). Not in .ci/run yet: about
# 3 minutes of tests on 2 shared cores besides the build (docs/performance.md).
TSAN_TESTS := bench/studies/studies_test bench/cli/cli_analysis_test bench/cli/cli_batch_test \
  bench/montecarlo/montecarlo_randomize_test
test-tsan: deps
	@test -f build/tsan/CMakeCache.txt || cmake --preset tsan $(CMAKE_QUIET) >/dev/null
	@cmake --build build/tsan -j $(JOBS) --target $(notdir $(TSAN_TESTS)) -- --no-print-directory | { grep -Ev '^(\[|Consolidate|Built target)' || true; }
	@status=0; for t in $(TSAN_TESTS); do \
	  start=$$(date +%s); \
	  if TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 handle_segv=0 $$TSAN_OPTIONS" build/tsan/$$t --gtest_brief=1 >build/tsan/$$(basename $$t).log 2>&1; then \
	    echo "$$(basename $$t): passed under ThreadSanitizer in $$(( $$(date +%s) - start )) s"; \
	  else \
	    echo "$$(basename $$t): FAILED (log: build/tsan/$$(basename $$t).log)" >&2; tail -n 40 build/tsan/$$(basename $$t).log >&2; status=1; \
	  fi; done; exit $$status

# the interpreter CMake built the Python module for (Debian's python3 by default)
BUILT_PYTHON = $(shell sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' $(BUILD_DIR)/CMakeCache.txt 2>/dev/null | head -1)

# the fuzz targets (tests/fuzz: INI reader, --set, events, the episodes.csv reader, a shard
# as merge reads it) under ASan + UBSan with clang's libFuzzer, FUZZ_SECONDS each from the
# corpus kept in tests/fuzz/corpus (builds only those); FUZZ_GROW=1 adds what they find
# there (scripts/run-fuzz --grow)
FUZZ_SECONDS ?= 20
FUZZ_TARGETS := fuzz_ini fuzz_set fuzz_event fuzz_episodes fuzz_merge
fuzz: deps
	@test -f build/fuzz/CMakeCache.txt || cmake --preset fuzz $(CMAKE_QUIET) >/dev/null
	@cmake --build build/fuzz -j $(JOBS) --target $(FUZZ_TARGETS) -- --no-print-directory | { grep -Ev '^(\[|Consolidate|Built target)' || true; }
	@scripts/run-fuzz build/fuzz $(FUZZ_SECONDS) $(if $(filter 1,$(FUZZ_GROW)),--grow)

# the mutation check (scripts/mutants): each mutant of scripts/mutants.list built in a copy
# of the tree (build/mutants) and the tests of its room run; fails when one survives.
# MUTANTS=NAME... runs those only. Not in .ci/run: about 15 min on 2 shared cores with a warm
# ccache, a second build of the rooms besides from a clean clone (docs/performance.md)
mutants: deps
	@scripts/mutants --jobs $(JOBS) $(MUTANTS)

bench: build
	@$(BUILD_DIR)/bench/perf/deltabench_perf
	@if [ -d $(BUILD_DIR)/python/deltabench ]; then \
	  PYTHONPATH=$(BUILD_DIR)/python $(BUILT_PYTHON) bench/perf/python_perf.py; fi

# README images (docs/images/) made by the bench: a snapshot and a sweep plot
images: build
	@scripts/make-images $(BUILD_DIR)

# the Debian package of this build (CPack): $(BUILD_DIR)/deltabench_<version>_<arch>.deb
package: build
	@cd $(BUILD_DIR) && cpack -G DEB 2>&1 | sed -n 's/^CPack: - package: \(.*\) generated\.$$/\1/p; /Error/p'

# cmake --install of this build (PREFIX=DIR for another prefix than /usr/local; DESTDIR too)
install: build
	@cmake --install $(BUILD_DIR) $(if $(PREFIX),--prefix $(PREFIX)) | { grep -v '^-- Up-to-date' || true; }

format:
	@git ls-files '*.h' '*.cc' | xargs clang-format -i

clean:
	@rm -rf build
