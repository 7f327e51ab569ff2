#include "bench/cli/mc_options.h"

#include <unistd.h>

#include "bench/io/errors.h"

namespace deltabench::bench {

void AddMonteCarloOptions(po::options_description& desc, MonteCarloArgs* a) {
  desc.add_options()("config", po::value(&a->config_path), "scenario file")(
      "episodes,n", po::value(&a->episodes), "episodes (per cell), >= 1")(
      "jobs,j", po::value(&a->jobs), "worker processes (default: every core)")(
      "seed", po::value(&a->seed),
      "master seed (default: episode.seed of the config); episode i has seed "
      "RandomStream(seed, i).NextU64()")("set", po::value(&a->sets)->composing(),
                                         "override a key: --set payload.mass=0.4")(
      "randomize", po::value(&a->randomize)->composing(),
      "draw a key per episode: --randomize 'payload.mass=uniform(0,0.4)'; also normal(mu,sigma), "
      "lognormal(mu,sigma) with optional min=, max=, and choice(a,b,...)")(
      "out", po::value(&a->out_dir), "output directory")("resume", po::bool_switch(&a->resume),
                                                         "continue the batch found in --out")(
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
    throw InputError("deltabench " + command + ": missing CONFIG (see deltabench " + command +
                     " --help)");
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

}  // namespace deltabench::bench
