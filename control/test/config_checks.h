#pragma once

// For the tests that a module's config check rejects each bad field on its own.

#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>

namespace deltabench::control::test {

/// Expects `check(bad)` to throw std::invalid_argument for each `bad`: the default Config
/// with one of `changes` applied (one field made bad at a time, in turn).
template <typename Config, typename Check>
void ExpectEachChangeRejected(const Check& check,
                              std::initializer_list<void (*)(Config&)> changes) {
  int n = 0;
  for (const auto change : changes) {
    Config bad;
    change(bad);
    EXPECT_THROW(check(bad), std::invalid_argument) << "change #" << n;
    ++n;
  }
}

}  // namespace deltabench::control::test
