// deltabench batch: N seeded episodes of a scenario on J worker processes.

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/mc_options.h"
#include "bench/cli/options.h"
#include "bench/cli/snapshot_options.h"
#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/montecarlo/batch.h"
#include "bench/montecarlo/mpi_batch.h"
#include "bench/montecarlo/randomize.h"
#include "bench/montecarlo/shard.h"
#include "bench/snapshot/snapshots.h"

namespace deltabench::bench {

int BatchCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine cl("batch");
  MonteCarloArgs a;
  AddMonteCarloOptions(cl.options(), &a);
  SnapshotArgs snapshot_args;  // --snapshot-at: first and worst episode, re-run after the batch
  AddSnapshotOptions(cl.options(), &snapshot_args);
  std::string shard_text;
  bool verbose = false;
  cl.options().add_options()(
      "shard", po::value(&shard_text),
      "K/N: run only the episodes with index % N == K-1 (a scheduler array task; "
      "combine the N directories with deltabench merge)")(
      "verbose", po::bool_switch(&verbose),
      "under mpirun: per-rank episodes and busy time on stderr");
  cl.positional().add("config", 1);
  const char* usage =
      "batch CONFIG --episodes N [--jobs J] [--seed S] [--set key=value ...]\n"
      "                 [--randomize key=dist ...] [--telemetry none|failed|all|first:K]\n"
      "                 [--controller-plugin PATH] [--episode-timeout S]\n"
      "                 [--resume [--retry-failed]] [--quiet] --out DIR";
  if (!cl.Parse(args, out, usage,
                "Runs N seeded episodes on J worker processes. Parameters listed in the config's\n"
                "[randomize] section (key = dist) or with --randomize are drawn per episode.\n"
                "Writes DIR/episodes.csv (one row per episode: index, seed, drawn parameters,\n"
                "metrics, status, reason; appended as episodes finish, sorted by index at the\n"
                "end), DIR/summary.json and DIR/summary.md (per metric mean, std, min, p5, p50,\n"
                "p95, max, 95 % CI of the mean; failure rate with its Wilson interval) and\n"
                "DIR/manifest.json. The same seed gives the same bytes whatever J. A batch\n"
                "killed at any point continues with --resume, byte-identical to an\n"
                "uninterrupted run. An episode past --episode-timeout is stopped (status\n"
                "timeout). Exit 0 when the batch is complete (failed flights are results),\n"
                "1 when the machine failed (an output that cannot be written, episodes whose\n"
                "worker was killed from outside: --resume flies them again), 2 for bad input\n"
                "or a directory in use or of another kind. --shard K/N runs one shard of a\n"
                "scheduler array (deltabench merge combines them); under mpirun the episodes\n"
                "are spread over the ranks, rank 0 writing the same files (docs/cluster.md)."))
    return kExitOk;
  a.seed_given = cl.Given("seed");
  ApplyControllerPluginOption(&a);
  if (a.config_path.empty()) cl.Fail("missing CONFIG");
  BatchCell cell;
  cell.scenario = LoadBatchScenario(a.config_path, a.sets, a.randomize);
  cell.config_path = a.config_path;
  cell.out_dir = a.out_dir;
  BatchOptions options =
      MonteCarloBatchOptions(a, "batch", args, err, cell.scenario.config.episode.seed);
  if (!shard_text.empty()) {
    const ShardSpec shard = ParseShard(shard_text);
    options.shard_index = shard.index;
    options.shard_count = shard.count;
  }
  CheckBatchSnapshots(snapshot_args, cell.scenario.config);
  std::vector<BatchCell> cells = {cell};
  BatchReport report;
  if (LaunchedByMpi()) {
    const MpiBatchResult mpi = RunBatchesMpi(cells, options);
    if (!mpi.root) return kExitOk;  // rank 0 reports
    report = mpi.report;
    if (verbose) PrintRankTimes(mpi.ranks, err);
  } else {
    report = RunBatches(cells, options);
  }
  if (const std::string lost = LostEpisodesText(cells, report); !lost.empty()) {
    // every other row is in episodes.csv; the lost ones are flown again by --resume
    err << "error: batch: " << lost;
    return kExitFailure;
  }
  const CellReport& r = report.cells[0];
  char line[256];
  std::snprintf(line, sizeof line,
                "%lld episodes (%lld run now, %lld resumed) on %d workers in %.1f s; %lld failed\n",
                static_cast<long long>(r.episodes), static_cast<long long>(r.ran),
                static_cast<long long>(r.episodes - r.ran), report.jobs, report.wall_s,
                static_cast<long long>(r.failed));
  out << line;
  const std::string md = a.out_dir + "/summary.md";
  if (std::filesystem::exists(md)) out << ReadFileText(md);
  if (options.shard_count >= 1) {
    out << "wrote " << a.out_dir << "/{episodes.csv, manifest.json} (shard " << shard_text
        << "; deltabench merge writes the summary)\n";
  } else {
    out << "wrote " << a.out_dir << "/{episodes.csv, summary.json, summary.md, manifest.json}\n";
  }
  WriteBatchSnapshots(snapshot_args, cell, options, out, err);
  return kExitOk;
}

}  // namespace deltabench::bench
