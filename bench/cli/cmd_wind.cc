// deltabench wind: dump one realisation of the configured wind field, at a fixed point or
// along the base reference trajectory, for inspection and external validation.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "bench/cli/commands.h"
#include "bench/cli/options.h"
#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario.h"
#include "control/trajectory.h"
#include "wind/wind_factory.h"
#include "wind/wind_series.h"

namespace deltabench::bench {

namespace {

// --dt as a whole number of physics ticks (0: every tick)
std::int64_t SampleEvery(double* dt, double physics_dt) {
  if (*dt == 0.0) *dt = physics_dt;
  const double every_f = *dt / physics_dt;
  const auto every = static_cast<std::int64_t>(std::llround(every_f));
  if (every < 1 || std::abs(every_f - static_cast<double>(every)) > 1e-9 * every_f) {
    throw InputError("deltabench wind --dt " + FormatDouble(*dt) +
                     ": expected a whole multiple of world.dt = " + FormatDouble(physics_dt) +
                     " s");
  }
  return every;
}

// where the wind is probed: along the base reference (--follow) or at a fixed point (--at,
// default world.initial_position)
wind::ProbePath Probe(const ScenarioConfig& config, bool follow, const std::string& at) {
  if (follow) {
    std::shared_ptr<control::Trajectory> trajectory =
        control::MakeTrajectory(config.reference.base, "base_trajectory");
    return [trajectory](double t) {
      const control::TrajectorySample s = trajectory->Sample(t);
      return wind::ProbeState{s.p, s.v};
    };
  }
  Eigen::Vector3d p = config.vehicle.world.initial_position;
  if (!at.empty()) {
    try {
      p = ParseVec3(at);
    } catch (const std::invalid_argument&) {
      throw InputError("deltabench wind --at '" + at + "': expected three comma-separated numbers");
    }
  }
  return wind::FixedPoint(p);
}

// the realisation: `duration` of the config's wind field along `path`, one sample in `every`
std::vector<wind::WindSample> RecordRealisation(const ScenarioConfig& config, double duration,
                                                const wind::ProbePath& path, std::int64_t every) {
  const double physics_dt = config.vehicle.world.dt;
  std::unique_ptr<wind::EpisodeWind> field;
  try {
    field = wind::MakeWindField(ResolveWindConfig(config), physics_dt, config.episode.seed);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const auto steps = static_cast<std::int64_t>(std::llround(duration / physics_dt));
  return wind::RecordWind(*field, physics_dt, steps, path, every);
}

// the CSV: '#' lines with the config, seed, step and every wind key, then the samples
std::string WindCsvText(const ScenarioConfig& config, const std::string& config_path, double dt,
                        double duration, bool follow, const std::vector<wind::WindSample>& series) {
  std::ostringstream text;
  text << "# deltabench wind realisation: config " << config_path << ", seed "
       << config.episode.seed << ", dt " << FormatDouble(dt) << " s, duration "
       << FormatDouble(duration) << " s, probe " << (follow ? "base_trajectory" : "fixed") << "\n";
  for (const auto& [key, value] : ParamTable::Scenario().Dump(config)) {
    if (key.rfind("wind.", 0) == 0) text << "# " << key << " = " << value << "\n";
  }
  wind::WriteWindCsv(text, series);
  return text.str();
}

}  // namespace

int WindCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& /*err*/) {
  CommandLine cl("wind");
  std::string config_path, at, out_path;
  std::vector<std::string> sets;
  double duration = 0.0;
  double dt = 0.0;
  std::uint64_t seed = 0;
  cl.options().add_options()("config", po::value(&config_path), "scenario file")(
      "duration", po::value(&duration), "length of the realisation [s]")(
      "dt", po::value(&dt), "sample step [s] (default: world.dt)")(
      "at", po::value(&at), "fixed probe point x,y,z [m] (default: world.initial_position)")(
      "follow", "probe follows the base reference trajectory")(
      "seed", po::value(&seed), "episode seed (default: episode.seed)")(
      "set", po::value(&sets)->composing(), "override a key")("out", po::value(&out_path),
                                                              "output CSV file");
  cl.positional().add("config", 1);
  if (!cl.Parse(args, out,
                "wind CONFIG --duration S [--dt DT] [--at x,y,z | --follow] [--seed N] --out "
                "wind.csv",
                "Writes one realisation of the [wind] section as CSV (t, probe position, wind\n"
                "velocity in the world frame), with the seed and every wind key in '#' header\n"
                "lines (pandas: read_csv(path, comment='#')). The series is the one an episode\n"
                "with the same seed meets at that point."))
    return kExitOk;
  if (config_path.empty()) cl.Fail("missing CONFIG");
  if (out_path.empty()) cl.Fail("missing --out FILE");
  if (!(duration > 0.0 && duration <= 1e6)) {
    throw InputError("deltabench wind --duration: expected a number in (0, 1e6] s");
  }
  if (!at.empty() && cl.Given("follow")) cl.Fail("give --at or --follow, not both");
  if (cl.Given("seed")) sets.push_back("episode.seed=" + std::to_string(seed));
  const ScenarioConfig config = LoadScenario(config_path, sets);
  const std::int64_t every = SampleEvery(&dt, config.vehicle.world.dt);
  const bool follow = cl.Given("follow");
  const std::vector<wind::WindSample> series =
      RecordRealisation(config, duration, Probe(config, follow, at), every);
  const std::string text = WindCsvText(config, config_path, dt, duration, follow, series);
  const std::filesystem::path parent = std::filesystem::path(out_path).parent_path();
  if (!parent.empty()) PrepareOutputDir(parent.string());
  WriteFileAtomic(out_path, text);
  out << "wrote " << series.size() << " samples to " << out_path << "\n";
  return kExitOk;
}

}  // namespace deltabench::bench
