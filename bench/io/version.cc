#include "bench/io/version.h"

namespace deltabench::bench {

std::string Version() { return DELTABENCH_VERSION; }
std::string BuildType() { return DELTABENCH_BUILD_TYPE; }

}  // namespace deltabench::bench
