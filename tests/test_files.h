#pragma once

// Helpers of the tests that read and compare files (no room of the bench needed).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

namespace deltabench::test {

/// The whole file as bytes ("" when it cannot be read).
inline std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Whether files `a` and `b` hold the same bytes, neither of them missing or empty (Slurp
/// reads a missing file as "", so two missing outputs would otherwise compare equal).
inline ::testing::AssertionResult SameFileBytes(const std::filesystem::path& a,
                                                const std::filesystem::path& b) {
  const std::string bytes_a = Slurp(a);
  const std::string bytes_b = Slurp(b);
  for (const auto& [path, bytes] : {std::pair{&a, &bytes_a}, std::pair{&b, &bytes_b}}) {
    if (bytes->empty()) {
      return ::testing::AssertionFailure()
             << *path << (std::filesystem::exists(*path) ? " is empty" : " is missing");
    }
  }
  if (bytes_a != bytes_b) {
    return ::testing::AssertionFailure() << a << " (" << bytes_a.size() << " bytes) and " << b
                                         << " (" << bytes_b.size() << " bytes) differ";
  }
  return ::testing::AssertionSuccess() << bytes_a.size() << " identical bytes";
}

/// A fresh directory path for one test, <gtest TempDir>/<suite>/<pid>/<name>: removed if an
/// earlier run left it, its parent created, the directory itself absent. Per process,
/// because ctest runs the tests of one file in parallel processes.
inline std::filesystem::path FreshDir(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / suite /
                                    std::to_string(::getpid()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir.parent_path());
  return dir;
}

/// FreshDir(suite, name), created: an empty directory.
inline std::filesystem::path EmptyDir(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir = FreshDir(suite, name);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace deltabench::test
