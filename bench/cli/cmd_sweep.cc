// deltabench sweep: a grid of Monte Carlo batches over any keys.

#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/mc_options.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/montecarlo/randomize.h"
#include "bench/scenario/param_types.h"
#include "bench/studies/sweep.h"

namespace deltabench::bench {

int SweepCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine cl("sweep");
  MonteCarloArgs a;
  std::vector<std::string> sweeps;
  std::string metrics = "base_rmse,base_max_error,ee_rmse";
  std::string compare;
  cl.options().add_options()("sweep", po::value(&sweeps)->composing(),
                             "a swept key: --sweep payload.mass=0:0.1:0.4 (inclusive range) or "
                             "--sweep controller=px4,ndob,ndob_hpf (list); repeat for a grid")(
      "metrics", po::value(&metrics)->default_value(metrics),
      "metrics shown in the table and plotted (comma-separated)")(
      "compare", po::value(&compare),
      "paired comparisons along this swept key (default: controller when swept)");
  AddMonteCarloOptions(cl.options(), &a);
  cl.positional().add("config", 1);
  const char* usage =
      "sweep CONFIG --sweep key=values [--sweep key=values ...] --episodes N [--jobs J]\n"
      "                 [--seed S] [--metrics a,b] [--compare KEY] [batch options] --out DIR";
  if (!ParseMonteCarloCommandLine(
          &cl, args, out, usage,
          "Runs a Cartesian grid of cells over the swept keys, each cell a batch of N\n"
          "episodes with the same master seed (episode i of every cell meets the same\n"
          "wind, draws and sensor noise). Writes DIR/cells/<cell>/ (each a batch output),\n"
          "DIR/sweep.csv (one row per cell and metric: mean, std, percentiles, CI,\n"
          "failure rate), DIR/sweep.md (the table, paired comparisons between the values\n"
          "of --compare: relative improvement with CI and Wilcoxon signed-rank p),\n"
          "DIR/paired.csv and DIR/<metric>.png (metric vs the first numeric key, one line\n"
          "per other cell coordinate, 95 % CI bars; needs gnuplot).",
          &a))
    return kExitOk;
  if (sweeps.empty()) cl.Fail("give at least one --sweep key=values");
  std::vector<SweepAxis> axes;
  for (const std::string& s : sweeps) axes.push_back(ParseSweepAxis(s));
  SweepOptions so;
  so.metrics = SplitList(metrics);
  ValidateMetricNames(so.metrics, "--metrics");
  if (cl.Given("compare")) {
    so.compare_key = ParamRef::Resolve(compare, "--compare").key();
  } else {
    for (const SweepAxis& axis : axes) {
      if (axis.key == "controller.name" && axis.values.size() > 1) so.compare_key = axis.key;
    }
  }
  if (a.config_path.empty()) cl.Fail("missing CONFIG");
  const BatchScenario base = LoadBatchScenario(a.config_path, a.sets, a.randomize);
  const BatchOptions options =
      MonteCarloBatchOptions(a, "sweep", args, err, base.config.episode.seed);
  return RunSweep(a.config_path, a.sets, a.randomize, axes, so, a.out_dir, options, out);
}

}  // namespace deltabench::bench
