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

.PHONY: all deps configure build demo test test-asan fuzz bench images package install format clean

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
