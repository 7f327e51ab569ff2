// deltabench merge: the shards of a batch (batch --shard K/N) into the files of one run.

#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/montecarlo/shard.h"

namespace deltabench::bench {

int MergeCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& /*err*/) {
  CommandLine cl("merge");
  std::vector<std::string> dirs;
  std::string out_dir;
  cl.options().add_options()("shards", po::value(&dirs)->composing(),
                             "shard directories (DIR_1 ... DIR_N, any order)")(
      "out", po::value(&out_dir), "output directory of the merged batch");
  cl.positional().add("shards", -1);
  if (!cl.Parse(
          args, out, "merge DIR_1 ... DIR_N --out DIR",
          "Merges the output directories of `deltabench batch ... --shard K/N` (K = 1..N)\n"
          "into DIR: episodes.csv, summary.json and summary.md byte-identical to a single\n"
          "run of the batch, manifest.json (that of shard 1 without batch.shard; batch.jobs\n"
          "is the sum over the shards, batch.merged_from lists the shard directories) and\n"
          "the telemetry kept by the shards. Checks first that every shard belongs to the\n"
          "same batch (manifest hash), is complete, and that none is missing or given twice;\n"
          "exit 2 naming the problem, nothing written."))
    return kExitOk;
  if (dirs.empty()) cl.Fail("no shard directories");
  if (out_dir.empty()) cl.Fail("missing --out DIR");
  const MergeReport r = MergeShards(dirs, out_dir);
  out << "merged " << dirs.size() << " shards: " << r.episodes << " episodes, " << r.failed
      << " failed";
  if (r.telemetry_files > 0) out << ", " << r.telemetry_files << " telemetry files";
  out << "\nwrote " << out_dir << "/{episodes.csv, summary.json, summary.md, manifest.json}\n";
  return kExitOk;
}

}  // namespace deltabench::bench
