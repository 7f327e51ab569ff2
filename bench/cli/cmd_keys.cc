// deltabench keys: every configuration key with its value, unit and accepted range.

#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/scenario/params.h"
#include "bench/scenario/scenario.h"

namespace deltabench::bench {

int KeysCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& /*err*/) {
  CommandLine cl("keys");
  std::string config_path;
  std::vector<std::string> sets;
  cl.options().add_options()("config", po::value(&config_path), "scenario file")(
      "set", po::value(&sets)->composing(), "override a key");
  cl.positional().add("config", 1);
  if (!cl.Parse(args, out, "keys [CONFIG] [--set key=value ...]",
                "Every configuration key with its resolved value, unit, the values it accepts (its "
                "range)\n"
                "and its meaning."))
    return kExitOk;
  const ScenarioConfig config = LoadScenario(config_path, sets);
  for (const Param& p : ParamTable::Scenario().params()) {
    out << p.key << " = " << p.format(config);
    if (!p.unit.empty()) out << "  [" << p.unit << "]";
    out << "  accepts " << p.expected << "\n    " << p.help << "\n";
  }
  return kExitOk;
}

}  // namespace deltabench::bench
