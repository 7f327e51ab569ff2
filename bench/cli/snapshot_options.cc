#include "bench/cli/snapshot_options.h"

namespace deltabench::bench {

void AddSnapshotOptions(po::options_description& desc, SnapshotArgs* a) {
  desc.add_options()("snapshot-at", po::value(&a->at),
                     "PNG snapshots at these times [s], comma-separated (headless EGL)")(
      "camera", po::value(&a->camera), "snapshot camera: chase | side | top | effector")(
      "size", po::value(&a->size), "snapshot size WIDTHxHEIGHT (default 1280x720)");
}

}  // namespace deltabench::bench
