#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "bench/cli/options.h"
#include "bench/montecarlo/batch.h"
#include "bench/studies/design_run.h"

namespace deltabench::bench {

/// The command-line options shared by batch, sweep and reproduce.
struct MonteCarloArgs {
  std::string config_path;
  std::int64_t episodes{0};
  int jobs{0};
  std::string seed_text;  ///< --seed as typed (checked by ParseSeedOption)
  std::uint64_t seed{1};
  bool seed_given{false};
  std::vector<std::string> sets;
  std::vector<std::string> randomize;
  std::string out_dir;
  bool resume{false};
  bool retry_failed{false};
  double episode_timeout{0.0};  ///< s; 0: DefaultEpisodeTimeout of each episode's duration
  std::string telemetry{"none"};
  bool quiet{false};
  std::string controller_plugin;  ///< --controller-plugin PATH ("" = none)
};

/// Adds CONFIG, --episodes (unless `episodes` is false: the analyses size their own designs),
/// --jobs, --seed, --set, --randomize, --out, --resume, --retry-failed, --episode-timeout,
/// --telemetry, --quiet and --controller-plugin to `desc`, stored in `a`.
void AddMonteCarloOptions(po::options_description& desc, MonteCarloArgs* a, bool episodes = true);

/// --controller-plugin PATH as the overrides controller.plugin=PATH, controller.name=plugin
/// put before the --set ones in a->sets (so a --set or a swept controller still wins);
/// checks --episode-timeout, which also bounds the plug-in's load check
/// (SetPluginLoadTimeLimit).
void ApplyControllerPluginOption(MonteCarloArgs* a);

/// CommandLine::Parse of a command that flies a batch (batch, sweep): false after --help;
/// otherwise notes whether --seed was given (a->seed_given) and applies
/// ApplyControllerPluginOption.
bool ParseMonteCarloCommandLine(CommandLine* cl, const std::vector<std::string>& args,
                                std::ostream& out, const std::string& usage,
                                const std::string& summary, MonteCarloArgs* a);

/// The help text of --episode-timeout (batch, sweep, reproduce, run).
std::string EpisodeTimeoutHelp();

/// Parses the text of a --seed option: a decimal integer in [0, 2^64 - 1], nothing else
/// (no sign, no wrap-around). Throws InputError naming the option and the value.
std::uint64_t ParseSeedOption(const std::string& text, const std::string& option = "--seed");

/// Checks --episode-timeout S: a number of seconds in (0, 1e9] (0: the default). Throws
/// InputError.
void CheckEpisodeTimeout(double seconds);

/// Checks the parsed options and turns them into BatchOptions (the master seed defaults to
/// `config_seed`; progress on `err` when it is a terminal and not --quiet). Throws
/// InputError naming the option (--episodes, --jobs, --seed, --episode-timeout checked
/// here, before any output directory is touched).
BatchOptions MonteCarloBatchOptions(const MonteCarloArgs& a, const std::string& command,
                                    const std::vector<std::string>& args, std::ostream& err,
                                    std::uint64_t config_seed);

/// The scenario and batch options of an analysis (sensitivity, envelope, falsify): the
/// options of `a` (its episodes set by the design later) and the `--fix KEY=VALUE` keys.
/// Throws InputError naming the option.
AnalysisContext MakeAnalysisContext(MonteCarloArgs* a, const std::vector<std::string>& fixes,
                                    const std::string& command,
                                    const std::vector<std::string>& args, std::ostream& err);

/// The help text of --fix.
const char* FixOptionHelp();

/// The command-line option of each option field of an analysis, field -> "--option":
/// {"budget", "--budget"}, {"fixed", "--fix"}.
using OptionFlags = std::vector<std::pair<std::string, std::string>>;

/// Throws `e`, the InputError being handled, as the user of the command line sees it: an
/// error of an option field (OptionError: its key() one of the fields of `flags`, its
/// message "FIELD ...") with FIELD replaced by the field's option, any other error as it is.
[[noreturn]] void RethrowNamingOptions(const InputError& e, const OptionFlags& flags);

}  // namespace deltabench::bench
