// deltabench falsify: the worst case of a metric within bounds, under a budget of episodes.

#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/mc_options.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/studies/falsify_run.h"
#include "common/number_text.h"

namespace deltabench::bench {

namespace {

// the command-line option of each option field of the analysis, for its errors
const OptionFlags& FalsifyFlags() {
  static const OptionFlags flags = {{"budget", "--budget"}, {"explore_fraction", "--explore"},
                                    {"starts", "--starts"}, {"algorithm", "--algorithm"},
                                    {"dims", "--search"},   {"search", "--search"},
                                    {"fixed", "--fix"}};
  return flags;
}

}  // namespace

int FalsifyCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CommandLine cl("falsify");
  MonteCarloArgs a;
  std::vector<std::string> searches, fixes;
  std::string objective = "max:base_max_error";
  SearchOptions so;
  double threshold = 0.0;
  bool keep_going = false;
  cl.options().add_options()("search", po::value(&searches)->composing(),
                             "a searched value and its bounds: --search gust.amplitude=0:5; a "
                             "disturbance parameter (see --fix) or any numeric key; repeat")(
      "objective", po::value(&objective)->default_value(objective),
      "max:METRIC or min:METRIC: the worst value sought")(
      "budget", po::value(&so.budget)->default_value(so.budget), "episodes in all at most")(
      "algorithm", po::value(&so.algorithm)->default_value(so.algorithm),
      "NLopt local derivative-free method: bobyqa, cobyla, neldermead or sbplx")(
      "starts", po::value(&so.starts)->default_value(so.starts),
      "local searches from the best explored points (flown side by side)")(
      "explore",
      po::value(&so.explore_fraction)
          ->default_value(so.explore_fraction, FormatShort(so.explore_fraction)),
      "share of the budget for the space-filling Sobol stage")(
      "threshold", po::value(&threshold), "stop once the objective reaches this value (SI units)")(
      "keep-going", po::bool_switch(&keep_going),
      "go on searching after a failed flight (default: a failure ends the search)")(
      "fix", po::value(&fixes)->composing(), FixOptionHelp());
  AddMonteCarloOptions(cl.options(), &a, false);
  cl.positional().add("config", 1);
  const char* usage =
      "falsify CONFIG --search KEY=LO:HI [--search KEY=LO:HI ...] [--objective max:METRIC]\n"
      "                 [--budget B] [--algorithm A] [--starts K] [--fix KEY=V] [batch options]\n"
      "                 --out DIR";
  if (!cl.Parse(
          args, out, usage,
          "What breaks the controller: a derivative-free search (Sobol exploration, then\n"
          "NLopt local searches side by side) for the worst value of a metric over\n"
          "structured disturbances (gust amplitude, direction, onset, rise; payload release;\n"
          "motion-capture drop-out) and scenario keys within bounds. Every evaluation flies\n"
          "the same episode seed, so the worst case replays exactly: DIR/worst_case.events\n"
          "is its event script and the command printed replays it with `run` (the viewer\n"
          "takes the same script). Writes DIR/rounds/NNN (a batch per round: --jobs,\n"
          "--resume), DIR/history.csv, DIR/falsify.md, DIR/worst_case.json and\n"
          "DIR/history.png."))
    return kExitOk;
  a.seed_given = cl.Given("seed");
  if (searches.empty()) cl.Fail("give at least one --search KEY=LO:HI");
  const AnalysisContext context = MakeAnalysisContext(&a, fixes, "falsify", args, err);
  FalsifySpec spec;
  for (const std::string& s : searches) {
    spec.search.push_back(ParseBoundedKey(s, "--search", context.scenario.config));
  }
  spec.objective = ParseObjective(objective, "--objective");
  if (cl.Given("threshold")) so.threshold = threshold;
  so.stop_on_failure = !keep_going;
  spec.options = so;
  try {
    return RunFalsify(context, spec, a.out_dir, a.sets, out);
  } catch (const InputError& e) {
    RethrowNamingOptions(e, FalsifyFlags());
  }
}

}  // namespace deltabench::bench
