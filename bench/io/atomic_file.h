#pragma once

#include <string>

namespace deltabench::bench {

/// Creates `dir` (and parents) and checks it is writable; throws InputError naming it.
void PrepareOutputDir(const std::string& dir);

/// The whole content of the file at `path`; throws std::runtime_error naming it when it
/// cannot be read.
std::string ReadFileText(const std::string& path);

/// Writes `text` to `path` atomically (a temporary file in the same directory, then a
/// rename), so that a reader never sees a half-written file.
void WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace deltabench::bench
