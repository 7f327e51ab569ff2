#pragma once

#include <string>

namespace deltabench::bench {

/// Project version ("0.1.0").
std::string Version();
/// Build type the binary was configured with ("Release", "Debug", ...).
std::string BuildType();

}  // namespace deltabench::bench
