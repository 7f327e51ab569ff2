// deltabench envelope: the failure probability over two factors, refined near its boundary.

#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/mc_options.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/studies/envelope_run.h"
#include "common/number_text.h"

namespace deltabench::bench {

namespace {

// the command-line option of each option field of the analysis, for its errors
const OptionFlags& EnvelopeFlags() {
  static const OptionFlags flags = {{"max_cell_episodes", "--max-cell-episodes"},
                                    {"extra_episodes", "--extra-episodes"},
                                    {"max_level", "--levels"},
                                    {"initial", "--grid"},
                                    {"episodes", "--episodes"},
                                    {"p_low", "--p-low"},
                                    {"p_high", "--p-high"},
                                    {"budget", "--budget"},
                                    {"level", "the confidence level"},
                                    {"fixed", "--fix"}};
  return flags;
}

}  // namespace

int EnvelopeCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine cl("envelope");
  MonteCarloArgs a;
  std::string x, y, fail_if;
  std::vector<std::string> fixes;
  EnvelopeOptions eo;
  cl.options().add_options()("x", po::value(&x),
                             "the first factor and its range: --x payload.mass=0:0.6 (any numeric "
                             "key or disturbance parameter, see --fix)")(
      "y", po::value(&y), "the second factor and its range: --y wind.speed=0:12")(
      "fail-if", po::value(&fail_if),
      "a failure besides a flight that ends early: METRIC>VALUE or METRIC<VALUE in SI units, "
      "e.g. base_max_error>0.3")("grid", po::value(&eo.initial)->default_value(eo.initial),
                                 "cells per axis at the start")(
      "levels", po::value(&eo.max_level)->default_value(eo.max_level),
      "refinements at most (a cell of level L has sides range / (grid 2^L))")(
      "episodes,n", po::value(&eo.episodes)->default_value(eo.episodes),
      "episodes flown in each new cell (at its centre)")(
      "extra-episodes", po::value(&eo.extra_episodes)->default_value(eo.extra_episodes),
      "episodes added per round to an undecided cell at the finest level")(
      "max-cell-episodes", po::value(&eo.max_cell_episodes)->default_value(eo.max_cell_episodes),
      "no cell gets more")(
      "p-low", po::value(&eo.p_low)->default_value(eo.p_low, FormatShort(eo.p_low)),
      "a cell is undecided while its Wilson interval reaches into [p-low, p-high]")(
      "p-high", po::value(&eo.p_high)->default_value(eo.p_high, FormatShort(eo.p_high)),
      "see --p-low")("budget", po::value(&eo.budget)->default_value(eo.budget),
                     "episodes in all at most (0: only the rules above bound it)")(
      "fix", po::value(&fixes)->composing(), FixOptionHelp());
  AddMonteCarloOptions(cl.options(), &a, false);
  cl.positional().add("config", 1);
  const char* usage =
      "envelope CONFIG --x KEY=LO:HI --y KEY=LO:HI [--fail-if METRIC>V] [--grid G] [--levels L]\n"
      "                 [--episodes N] [--budget B] [--fix KEY=V] [batch options] --out DIR";
  if (!cl.Parse(
          args, out, usage,
          "Where the controller fails: the probability that an episode fails (its flight\n"
          "ends early, or --fail-if holds) over two factors, per cell with its Wilson\n"
          "interval, refined where it is undecided or where the 50 % boundary passes.\n"
          "Each cell's episodes fly at its centre; episode k of every cell has the same seed\n"
          "(common random numbers). Writes DIR/rounds/NN (a batch per round: --jobs,\n"
          "--resume), DIR/envelope.csv, DIR/contour.csv, DIR/envelope.md and\n"
          "DIR/envelope.png (the map with its 50 % contour)."))
    return kExitOk;
  a.seed_given = cl.Given("seed");
  if (!cl.Given("x") || !cl.Given("y")) cl.Fail("give both --x KEY=LO:HI and --y KEY=LO:HI");
  const AnalysisContext context = MakeAnalysisContext(&a, fixes, "envelope", args, err);
  EnvelopeSpec spec;
  spec.x = ParseBoundedKey(x, "--x", context.scenario.config);
  spec.y = ParseBoundedKey(y, "--y", context.scenario.config);
  if (cl.Given("fail-if")) spec.fail_if = ParseFailIf(fail_if, "--fail-if");
  spec.options = eo;
  try {
    return RunEnvelope(context, spec, a.out_dir, out);
  } catch (const InputError& e) {
    RethrowNamingOptions(e, EnvelopeFlags());
  }
}

}  // namespace deltabench::bench
