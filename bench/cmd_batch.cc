// deltabench batch: N seeded episodes of a scenario on J worker processes.

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <ostream>

#include "bench/batch.h"
#include "bench/outputs.h"
#include "bench/commands.h"
#include "bench/errors.h"
#include "bench/options.h"
#include "bench/mc_options.h"
#include "bench/mpi_batch.h"
#include "bench/shard.h"
#include "bench/randomize.h"
#include "bench/snapshots.h"

namespace deltabench::bench {

void AddMonteCarloOptions(po::options_description& desc, MonteCarloArgs* a) {
  desc.add_options()("config", po::value(&a->config_path), "scenario file")(
      "episodes,n", po::value(&a->episodes), "episodes (per cell), >= 1")(
      "jobs,j", po::value(&a->jobs), "worker processes (default: every core)")(
      "seed", po::value(&a->seed),
      "master seed (default: episode.seed of the config); episode i has seed "
      "RandomStream(seed, i).NextU64()")(
      "set", po::value(&a->sets)->composing(), "override a key: --set payload.mass=0.4")(
      "randomize", po::value(&a->randomize)->composing(),
      "draw a key per episode: --randomize 'payload.mass=uniform(0,0.4)'; also normal(mu,sigma), "
      "lognormal(mu,sigma) with optional min=, max=, and choice(a,b,...)")(
      "out", po::value(&a->out_dir), "output directory")(
      "resume", po::bool_switch(&a->resume), "continue the batch found in --out")(
      "telemetry", po::value(&a->telemetry)->default_value("none"),
      "time series kept per episode: none, failed, all or first:K")(
      "quiet,q", po::bool_switch(&a->quiet), "no progress display")(
      "controller-plugin", po::value(&a->controller_plugin),
      "fly a controller plug-in .so (same as --set controller.plugin=PATH --set "
      "controller.name=plugin; its keys: the [plugin] section)");
}

void ApplyControllerPluginOption(MonteCarloArgs* a) {
  if (a->controller_plugin.empty()) return;
  a->sets.insert(a->sets.begin(),
                 {"controller.plugin=" + a->controller_plugin, "controller.name=plugin"});
}

BatchOptions MonteCarloBatchOptions(const MonteCarloArgs& a, const std::string& command,
                                    const std::vector<std::string>& args, std::ostream& err,
                                    std::uint64_t config_seed) {
  if (a.config_path.empty()) {
    throw InputError("deltabench " + command + ": missing CONFIG (see deltabench " + command + " --help)");
  }
  if (a.out_dir.empty()) throw InputError("deltabench " + command + ": missing --out DIR");
  // --episodes and --jobs are checked by RunBatches, before anything is written
  BatchOptions o;
  o.episodes = a.episodes;
  o.jobs = a.jobs;
  o.seed = a.seed_given ? a.seed : config_seed;
  o.resume = a.resume;
  o.telemetry = ParseTelemetryPolicy(a.telemetry);
  if (!a.quiet && ::isatty(STDERR_FILENO)) o.progress = &err;
  o.command_line = {"deltabench", command};
  o.command_line.insert(o.command_line.end(), args.begin(), args.end());
  return o;
}

int BatchCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description desc("options");
  MonteCarloArgs a;
  desc.add_options()("help,h", "this text");
  AddMonteCarloOptions(desc, &a);
  SnapshotArgs snapshot_args;  // --snapshot-at: first and worst episode, re-run after the batch
  AddSnapshotOptions(desc, &snapshot_args);
  std::string shard_text;
  bool verbose = false;
  desc.add_options()("shard", po::value(&shard_text),
                     "K/N: run only the episodes with index % N == K-1 (a scheduler array task; "
                     "combine the N directories with deltabench merge)")(
      "verbose", po::bool_switch(&verbose), "under mpirun: per-rank episodes and busy time on stderr");
  po::positional_options_description pos;
  pos.add("config", 1);
  const po::variables_map vm = ParseArgs("batch", args, desc, pos);
  const char* usage =
      "batch CONFIG --episodes N [--jobs J] [--seed S] [--set key=value ...]\n"
      "                 [--randomize key=dist ...] [--telemetry none|failed|all|first:K]\n"
      "                 [--controller-plugin PATH] [--resume] [--quiet] --out DIR";
  if (vm.count("help")) {
    PrintHelp(out, usage,
              "Runs N seeded episodes on J worker processes. Parameters listed in the config's\n"
              "[randomize] section (key = dist) or with --randomize are drawn per episode.\n"
              "Writes DIR/episodes.csv (one row per episode: index, seed, drawn parameters,\n"
              "metrics, status, reason; appended as episodes finish, sorted by index at the\n"
              "end), DIR/summary.json and DIR/summary.md (per metric mean, std, min, p5, p50,\n"
              "p95, max, 95 % CI of the mean; failure rate with its Wilson interval) and\n"
              "DIR/manifest.json. The same seed gives the same bytes whatever J. A killed\n"
              "batch continues with --resume. Exit 0 when the batch is complete (failed\n"
              "episodes are results), 2 for bad input. --shard K/N runs one shard of a\n"
              "scheduler array (deltabench merge combines them); under mpirun the episodes\n"
              "are spread over the ranks, rank 0 writing the same files (docs/cluster.md).",
              desc);
    return kExitOk;
  }
  a.seed_given = vm.count("seed") > 0;
  ApplyControllerPluginOption(&a);
  if (a.config_path.empty()) throw InputError("deltabench batch: missing CONFIG (see deltabench batch --help)");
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
