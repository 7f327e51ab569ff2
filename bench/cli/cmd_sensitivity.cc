// deltabench sensitivity: Sobol indices of episode metrics over randomised factors.

#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/mc_options.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/montecarlo/shard.h"
#include "bench/scenario/param_types.h"
#include "bench/studies/sensitivity.h"

namespace deltabench::bench {

namespace {

// the command-line option of each option field of the analysis, for its errors
const OptionFlags& SensitivityFlags() {
  static const OptionFlags flags = {{"factors", "--factor"},
                                    {"samples", "--samples"},
                                    {"resamples", "--bootstrap"},
                                    {"metrics", "--metrics"},
                                    {"fixed", "--fix"}};
  return flags;
}

}  // namespace

int SensitivityCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine cl("sensitivity");
  MonteCarloArgs a;
  std::vector<std::string> factors;
  std::vector<std::string> fixes;
  std::string metrics = "base_rmse";
  std::vector<std::string> metric;
  std::string noise = "factor";
  std::string shard_text;
  std::int64_t samples = 0;
  int bootstrap = 1000;
  cl.options().add_options()("factor", po::value(&factors)->composing(),
                             "a factor and its distribution: --factor 'wind.speed=uniform(0,5)'; "
                             "also normal(mu,sigma), lognormal(mu,sigma) with min=, max=; any "
                             "numeric key or disturbance parameter (see --fix); repeat")(
      "samples,N", po::value(&samples),
      "Saltelli base samples N (episodes: N x (factors + noise + 2)); a power of two is best")(
      "metrics", po::value(&metrics)->default_value(metrics),
      "metrics analysed (comma-separated; each gets a table and a chart)")(
      "metric", po::value(&metric)->composing(), "one metric analysed (repeatable; as --metrics)")(
      "noise", po::value(&noise)->default_value(noise),
      "the wind / sensor realisation (episode seed): 'factor' (an index of its own) or "
      "'fixed' (one seed for every episode)")("bootstrap",
                                              po::value(&bootstrap)->default_value(bootstrap),
                                              "bootstrap resamples of the intervals")(
      "fix", po::value(&fixes)->composing(), FixOptionHelp())(
      "shard", po::value(&shard_text),
      "run only shard K/N of the design (merge the shards' DIR/design, then --resume)");
  AddMonteCarloOptions(cl.options(), &a, false);
  cl.positional().add("config", 1);
  const char* usage =
      "sensitivity CONFIG --factor KEY=DIST [--factor KEY=DIST ...] --samples N\n"
      "                 [--metrics a,b] [--noise factor|fixed] [--fix KEY=V] [batch options]\n"
      "                 --out DIR";
  if (!cl.Parse(args, out, usage,
                "Global sensitivity: which uncertainty drives a metric. Flies Saltelli's design\n"
                "(quasi-random Sobol points through each factor's distribution; N x (d + 2)\n"
                "episodes, the episode seed counted as one more factor unless --noise fixed)\n"
                "on the batch engine (DIR/design is a batch directory: --jobs, --resume, --shard,\n"
                "mpirun) and writes DIR/sensitivity.csv, DIR/sensitivity.md and\n"
                "DIR/sensitivity_<metric>.png: first-order S_i and total-effect S_Ti indices\n"
                "with bootstrap intervals. A sample with a failed episode is left out and\n"
                "counted (use `envelope` for where flights fail)."))
    return kExitOk;
  a.seed_given = cl.Given("seed");
  if (!cl.Given("samples")) cl.Fail("missing --samples N");
  if (noise != "factor" && noise != "fixed") {
    throw InputError("--noise '" + noise + "': expected factor or fixed");
  }
  AnalysisContext context = MakeAnalysisContext(&a, fixes, "sensitivity", args, err);
  if (!shard_text.empty()) {
    const ShardSpec shard = ParseShard(shard_text);
    context.options.shard_index = shard.index;
    context.options.shard_count = shard.count;
  }
  SensitivityOptions so;
  for (const std::string& f : factors) {
    so.factors.push_back(ParseSensitivityFactor(f, "--factor", context.scenario.config));
  }
  so.metrics = metric.empty() ? SplitList(metrics) : metric;
  so.samples = samples;
  so.noise_factor = noise == "factor";
  so.resamples = bootstrap;
  // (the analysis checks it too, by field; the command line says what to type)
  if (so.factors.empty()) throw InputError("give at least one --factor KEY=DIST");
  try {
    return RunSensitivity(context, so, a.out_dir, out);
  } catch (const InputError& e) {
    RethrowNamingOptions(e, SensitivityFlags());
  }
}

}  // namespace deltabench::bench
