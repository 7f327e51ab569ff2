#pragma once

// What the fuzz targets share: the contract they check. Bad input of any shape is an
// InputError (exit code 2 with a message); anything else escaping the parser (another
// exception, a crash, a sanitizer report) is a bug, reported by aborting.

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "bench/io/errors.h"

namespace deltabench::fuzz {

/// Runs `parse`; returns when it succeeds or throws InputError, aborts otherwise.
template <typename F>
void ExpectInputErrorOnly(F parse) {
  try {
    parse();
  } catch (const bench::InputError&) {
    // the contract: bad input is reported as such
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace deltabench::fuzz
