// deltabench batch: N seeded episodes of a scenario on J worker processes.

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>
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

namespace {

// the command line of `batch`: the Monte Carlo options, the snapshots, --shard, --verbose
struct BatchArgs {
  MonteCarloArgs mc;
  SnapshotArgs snapshots;  // --snapshot-at: first and worst episode, re-run after the batch
  std::string shard_text;
  bool verbose{false};
};

// Parses `args` into *b; false after --help (printed on `out`).
bool ParseBatchArgs(const std::vector<std::string>& args, std::ostream& out, BatchArgs* b) {
  CommandLine cl("batch");
  MonteCarloArgs& a = b->mc;
  AddMonteCarloOptions(cl.options(), &a);
  AddSnapshotOptions(cl.options(), &b->snapshots);
  cl.options().add_options()(
      "shard", po::value(&b->shard_text),
      "K/N: run only the episodes with index % N == K-1 (a scheduler array task; "
      "combine the N directories with deltabench merge)")(
      "verbose", po::bool_switch(&b->verbose),
      "under mpirun: per-rank episodes and busy time on stderr");
  cl.positional().add("config", 1);
  const char* usage =
      "batch CONFIG --episodes N [--jobs J] [--seed S] [--set key=value ...]\n"
      "                 [--randomize key=dist ...] [--telemetry none|failed|all|first:K]\n"
      "                 [--controller-plugin PATH] [--episode-timeout S]\n"
      "                 [--resume [--retry-failed]] [--quiet] --out DIR";
  if (!ParseMonteCarloCommandLine(
          &cl, args, out, usage,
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
          "are spread over the ranks, rank 0 writing the same files (docs/cluster.md).",
          &a))
    return false;
  if (a.config_path.empty()) cl.Fail("missing CONFIG");
  return true;
}

// Flies the batch, on the MPI ranks of an mpirun launch or on worker processes; the report
// on rank 0 (and without MPI), nothing on the other ranks.
std::optional<BatchReport> FlyBatch(std::vector<BatchCell>& cells, const BatchOptions& options,
                                    bool verbose, std::ostream& err) {
  if (!LaunchedByMpi()) return RunBatches(cells, options);
  const MpiBatchResult mpi = RunBatchesMpi(cells, options);
  if (!mpi.root) return std::nullopt;  // rank 0 reports
  if (verbose) PrintRankTimes(mpi.ranks, err);
  return mpi.report;
}

// The batch's line of counts, its summary.md and what it wrote.
void PrintBatchReport(const BatchReport& report, const BatchArgs& b, const BatchOptions& options,
                      std::ostream& out) {
  const CellReport& r = report.cells[0];
  char line[256];
  std::snprintf(line, sizeof line,
                "%lld episodes (%lld run now, %lld resumed) on %d workers in %.1f s; %lld failed\n",
                static_cast<long long>(r.episodes), static_cast<long long>(r.ran),
                static_cast<long long>(r.episodes - r.ran), report.jobs, report.wall_s,
                static_cast<long long>(r.failed));
  out << line;
  const std::string md = b.mc.out_dir + "/summary.md";
  if (std::filesystem::exists(md)) out << ReadFileText(md);
  if (options.shard_count >= 1) {
    out << "wrote " << b.mc.out_dir << "/{episodes.csv, manifest.json} (shard " << b.shard_text
        << "; deltabench merge writes the summary)\n";
  } else {
    out << "wrote " << b.mc.out_dir << "/{episodes.csv, summary.json, summary.md, manifest.json}\n";
  }
}

}  // namespace

int BatchCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  BatchArgs b;
  if (!ParseBatchArgs(args, out, &b)) return kExitOk;
  const MonteCarloArgs& a = b.mc;
  BatchCell cell;
  cell.scenario = LoadBatchScenario(a.config_path, a.sets, a.randomize);
  cell.config_path = a.config_path;
  cell.out_dir = a.out_dir;
  BatchOptions options =
      MonteCarloBatchOptions(a, "batch", args, err, cell.scenario.config.episode.seed);
  if (!b.shard_text.empty()) {
    const ShardSpec shard = ParseShard(b.shard_text);
    options.shard_index = shard.index;
    options.shard_count = shard.count;
  }
  CheckBatchSnapshots(b.snapshots, cell.scenario.config);
  std::vector<BatchCell> cells = {cell};
  const std::optional<BatchReport> report = FlyBatch(cells, options, b.verbose, err);
  if (!report) return kExitOk;
  if (const std::string lost = LostEpisodesText(cells, *report); !lost.empty()) {
    // every other row is in episodes.csv; the lost ones are flown again by --resume
    err << "error: batch: " << lost;
    return kExitFailure;
  }
  PrintBatchReport(*report, b, options, out);
  WriteBatchSnapshots(b.snapshots, cell, options, out, err);
  return kExitOk;
}

}  // namespace deltabench::bench
