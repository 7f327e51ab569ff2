#pragma once

#include "bench/cli/options.h"
#include "bench/snapshot/snapshots.h"

namespace deltabench::bench {

/// Adds the snapshot options of `run` and `batch` (--snapshot-at, --camera and --size) to
/// `desc`, stored in `a`.
void AddSnapshotOptions(po::options_description& desc, SnapshotArgs* a);

}  // namespace deltabench::bench
