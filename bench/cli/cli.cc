#include "bench/cli/cli.h"

#include <algorithm>
#include <exception>
#include <optional>
#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/interrupt.h"
#include "bench/io/errors.h"
#include "bench/io/version.h"
#include "physics/aerial_manipulator.h"

namespace deltabench::bench {
namespace {

void PrintUsage(std::ostream& out) {
  out << "deltabench " << Version()
      << " — a test bench for aerial manipulators (quadrotor + delta arm + payload)\n\n"
         "usage: deltabench COMMAND [ARGS...]\n"
         "       deltabench COMMAND --help   (options of one command)\n\n"
         "commands:\n";
  // the names in a column as wide as the longest one and two spaces (a fixed width of 10
  // cut "sensitivity" to "sensitivit" and ran it into its summary)
  std::size_t width = 0;
  for (const CommandInfo& c : Commands()) width = std::max(width, std::string(c.name).size());
  for (const CommandInfo& c : Commands()) {
    std::string name = c.name;
    name.resize(width + 2, ' ');
    out << "  " << name << c.summary << "\n";
  }
  out << "\n  --version  print the version, build type and Bullet version\n"
         "  --help     this text\n\n"
         "Exit codes: 0 ok, 1 an episode or check failed, 2 bad input.\n";
}

}  // namespace

const std::vector<CommandInfo>& Commands() {
  static const std::vector<CommandInfo> commands = {
      {"run", "run CONFIG [--set key=value ...] [--seed N] [--out DIR]",
       "one episode: summary, telemetry.csv, summary.json, manifest.json", &RunCommand},
      {"snapshot", "snapshot CONFIG --at T1,T2,... --out DIR",
       "PNG frames of an episode, rendered headless (EGL)", &SnapshotCommand},
      {"view", "view CONFIG [--script FILE] [--screenshot out.png] [--exit-after S]",
       "interactive viewer: fly live, change wind / payload / controller", &ViewCommand},
      {"wind", "wind CONFIG --duration S [--at x,y,z | --follow] --out wind.csv",
       "dump one realisation of the configured wind field", &WindCommand},
      {"kin", "kin [CONFIG] (--fk q1,q2,q3 | --ik x,y,z) [--set key=value ...]",
       "delta-arm kinematics for the configured geometry", &KinCommand},
      {"sim", "sim [CONFIG] [--duration S] [--set key=value ...]",
       "passive simulation: rotors at hover speed, servos holding; prints drift and closure",
       &SimCommand},
      {"keys", "keys [CONFIG] [--set key=value ...]",
       "every configuration key with its value, unit and accepted range", &KeysCommand},
      {"configs", "configs [--path]",
       "the shipped scenario files: where they are, what each one is", &ConfigsCommand},
      {"batch", "batch CONFIG --episodes N [--jobs J] [--seed S] --out DIR",
       "Monte Carlo batch: N seeded episodes on J worker processes, statistics", &BatchCommand},
      {"merge", "merge DIR_1 ... DIR_N --out DIR",
       "the shards of a batch (batch --shard K/N) into the files of one run", &MergeCommand},
      {"sweep", "sweep CONFIG --sweep key=values ... --episodes N --out DIR",
       "grid of batches over any keys: table, paired comparisons, plots", &SweepCommand},
      {"reproduce", "reproduce --out DIR [--episodes N]",
       "the reference study's three experiments and their tables", &ReproduceCommand},
      {"sensitivity", "sensitivity CONFIG --factor KEY=DIST ... --samples N --out DIR",
       "Sobol indices: which uncertainty drives a metric (Saltelli design)", &SensitivityCommand},
      {"envelope", "envelope CONFIG --x KEY=LO:HI --y KEY=LO:HI --out DIR",
       "failure probability map over two factors, refined near its boundary", &EnvelopeCommand},
      {"falsify", "falsify CONFIG --search KEY=LO:HI ... --budget B --out DIR",
       "worst case of a metric within bounds (NLopt), replayable with run", &FalsifyCommand},
      {"demo", "demo", "the default job run by `make demo`", &DemoCommand},
  };
  return commands;
}

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    PrintUsage(out);
    return args.empty() ? kExitBadInput : kExitOk;
  }
  if (args[0] == "--version") {
    out << "deltabench " << Version() << " (" << BuildType() << ", Bullet "
        << physics::AerialManipulator::BulletVersion() / 100 << "."
        << physics::AerialManipulator::BulletVersion() % 100 << ", double precision)\n";
    return kExitOk;
  }
  for (const CommandInfo& c : Commands()) {
    if (args[0] != c.name) continue;
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    // the commands that write a directory over a long time say what an interrupt leaves
    const std::string name = c.name;
    const bool resumable = name == "batch" || name == "sweep" || name == "reproduce" ||
                           name == "sensitivity" || name == "envelope" || name == "falsify";
    std::optional<InterruptNotice> notice;
    if (resumable || name == "run") notice.emplace(name, rest, OptionValue(rest, "out"), resumable);
    try {
      return c.run(rest, out, err);
    } catch (const InputError& e) {
      err << "error: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      err << "error: " << c.name << ": " << e.what() << "\n";
      return kExitFailure;
    }
  }
  err << "error: unknown command '" << args[0] << "' (see deltabench --help)\n";
  return kExitBadInput;
}

}  // namespace deltabench::bench
