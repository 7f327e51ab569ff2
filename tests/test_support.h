#pragma once

// Helpers shared by the CLI and batch tests (and those of tests/test_files.h).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bench/cli/cli.h"
#include "tests/test_files.h"

namespace deltabench::test {

/// Exit code and the two output streams of one in-process `deltabench ARGS...`.
struct CliResult {
  int code;
  std::string out, err;
};

inline CliResult Cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = bench::RunCli(args, out, err);
  return {code, out.str(), err.str()};
}

/// Exit code of one in-process `deltabench ARGS...`, its two output streams into *out_text
/// and *err_text.
inline int Cli(const std::vector<std::string>& args, std::string* out_text, std::string* err_text) {
  CliResult r = Cli(args);
  *out_text = std::move(r.out);
  *err_text = std::move(r.err);
  return r.code;
}

/// Exit code of one in-process `deltabench ARGS...`, its standard error into *err_text.
inline int Cli(const std::vector<std::string>& args, std::string* err_text) {
  CliResult r = Cli(args);
  *err_text = std::move(r.err);
  return r.code;
}

}  // namespace deltabench::test
