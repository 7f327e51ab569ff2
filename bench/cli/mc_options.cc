#include "bench/cli/mc_options.h"

#include <unistd.h>

#include <limits>

#include "bench/io/errors.h"
#include "bench/montecarlo/randomize.h"
#include "bench/scenario/plugin_library.h"
#include "common/number_text.h"

namespace deltabench::bench {

void AddMonteCarloOptions(po::options_description& desc, MonteCarloArgs* a, bool episodes) {
  desc.add_options()("config", po::value(&a->config_path), "scenario file");
  if (episodes)
    desc.add_options()("episodes,n", po::value(&a->episodes), "episodes (per cell), >= 1");
  desc.add_options()("jobs,j", po::value(&a->jobs), "worker processes (default: every core)")(
      "seed", po::value(&a->seed_text),
      "master seed, an integer in [0, 2^64-1] (default: episode.seed of the config); "
      "episode i has seed RandomStream(seed, i).NextU64()")(
      "set", po::value(&a->sets)->composing(), "override a key: --set payload.mass=0.4")(
      "randomize", po::value(&a->randomize)->composing(),
      "draw a key per episode: --randomize 'payload.mass=uniform(0,0.4)'; also normal(mu,sigma), "
      "lognormal(mu,sigma) with optional min=, max=, and choice(a,b,...)")(
      "out", po::value(&a->out_dir), "output directory")(
      "resume", po::bool_switch(&a->resume),
      "continue the batch found in --out (episodes lost to the machine run again)")(
      "retry-failed", po::bool_switch(&a->retry_failed),
      "with --resume: also fly the episodes whose recorded outcome is a failure again")(
      "episode-timeout", po::value(&a->episode_timeout), EpisodeTimeoutHelp().c_str())(
      "telemetry", po::value(&a->telemetry)->default_value("none"),
      "time series kept per episode: none, failed, all or first:K")(
      "quiet,q", po::bool_switch(&a->quiet), "no progress display")(
      "controller-plugin", po::value(&a->controller_plugin),
      "fly a controller plug-in .so (same as --set controller.plugin=PATH --set "
      "controller.name=plugin; its keys: the [plugin] section)");
}

std::string EpisodeTimeoutHelp() {
  return "wall-clock limit per episode [s], the time the command is stopped (Ctrl-Z, a "
         "scheduler's suspend) left out; past it the episode is stopped and recorded as "
         "timeout (default: max(60 s, 20 x episode.duration))";
}

std::uint64_t ParseSeedOption(const std::string& text, const std::string& option) {
  std::uint64_t seed = 0;
  if (!ParseUint64(text, &seed)) {
    throw InputError(option + " '" + text + "': expected an integer in [0, " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]");
  }
  return seed;
}

void CheckEpisodeTimeout(double seconds) {
  if (!(seconds >= 0.0 && seconds <= 1e9)) {
    throw InputError("--episode-timeout " + FormatShort(seconds) +
                     ": expected seconds in (0, 1e9] (0: the default, max(60 s, 20 x "
                     "episode.duration))");
  }
}

void ApplyControllerPluginOption(MonteCarloArgs* a) {
  CheckEpisodeTimeout(a->episode_timeout);
  if (a->episode_timeout > 0.0) SetPluginLoadTimeLimit(a->episode_timeout);
  if (a->controller_plugin.empty()) return;
  a->sets.insert(a->sets.begin(),
                 {"controller.plugin=" + a->controller_plugin, "controller.name=plugin"});
}

bool ParseMonteCarloCommandLine(CommandLine* cl, const std::vector<std::string>& args,
                                std::ostream& out, const std::string& usage,
                                const std::string& summary, MonteCarloArgs* a) {
  if (!cl->Parse(args, out, usage, summary)) return false;
  a->seed_given = cl->Given("seed");
  ApplyControllerPluginOption(a);
  return true;
}

BatchOptions MonteCarloBatchOptions(const MonteCarloArgs& a, const std::string& command,
                                    const std::vector<std::string>& args, std::ostream& err,
                                    std::uint64_t config_seed) {
  if (a.config_path.empty()) {
    throw InputError("deltabench " + command + ": missing CONFIG (see deltabench " + command +
                     " --help)");
  }
  if (a.out_dir.empty()) throw InputError("deltabench " + command + ": missing --out DIR");
  // checked again by RunBatches; here, before any output directory is locked or created
  if (a.episodes < 1 || a.episodes > kMaxEpisodes) {
    throw InputError("--episodes " + std::to_string(a.episodes) + ": expected an integer in [1, " +
                     std::to_string(kMaxEpisodes) + "]");
  }
  if (a.jobs < 0 || a.jobs > 4096) {
    throw InputError("--jobs " + std::to_string(a.jobs) +
                     ": expected an integer in [1, 4096] (0 or none: every core)");
  }
  CheckEpisodeTimeout(a.episode_timeout);
  BatchOptions o;
  o.episodes = a.episodes;
  o.jobs = a.jobs;
  o.seed = a.seed_given ? ParseSeedOption(a.seed_text) : config_seed;
  o.resume = a.resume || a.retry_failed;
  o.retry_failed = a.retry_failed;
  o.episode_timeout_s = a.episode_timeout;
  o.telemetry = ParseTelemetryPolicy(a.telemetry);
  if (!a.quiet && ::isatty(STDERR_FILENO)) o.progress = &err;
  o.command_line = {"deltabench", command};
  o.command_line.insert(o.command_line.end(), args.begin(), args.end());
  return o;
}

AnalysisContext MakeAnalysisContext(MonteCarloArgs* a, const std::vector<std::string>& fixes,
                                    const std::string& command,
                                    const std::vector<std::string>& args, std::ostream& err) {
  ApplyControllerPluginOption(a);
  if (a->config_path.empty()) {
    throw InputError("deltabench " + command + ": missing CONFIG (see deltabench " + command +
                     " --help)");
  }
  AnalysisContext c;
  c.config_path = a->config_path;
  c.scenario = LoadBatchScenario(a->config_path, a->sets, a->randomize);
  if (a->episodes == 0) a->episodes = 1;  // the designs size the batches
  c.options = MonteCarloBatchOptions(*a, command, args, err, c.scenario.config.episode.seed);
  for (const std::string& f : fixes)
    c.fixed.push_back(ParseFixedKey(f, "--fix", c.scenario.config));
  return c;
}

const char* FixOptionHelp() {
  return "hold a key at one value in every episode: a disturbance parameter (gust.amplitude, "
         "gust.direction, gust.elevation, gust.time, gust.rise, gust.hold, release.time, "
         "dropout.time, dropout.duration) or a scenario key, e.g. --fix gust.time=3";
}

void RethrowNamingOptions(const InputError& e, const OptionFlags& flags) {
  const std::string text = e.what();
  for (const auto& [field, option] : flags) {
    if (e.key() == field && text.rfind(field, 0) == 0) {
      throw InputError(option + text.substr(field.size()));
    }
  }
  throw;
}

}  // namespace deltabench::bench
