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
  const double physics_dt = config.vehicle.world.dt;
  if (dt == 0.0) dt = physics_dt;
  const double every_f = dt / physics_dt;
  const auto every = static_cast<std::int64_t>(std::llround(every_f));
  if (every < 1 || std::abs(every_f - static_cast<double>(every)) > 1e-9 * every_f) {
    throw InputError("deltabench wind --dt " + FormatDouble(dt) +
                     ": expected a whole multiple of world.dt = " + FormatDouble(physics_dt) +
                     " s");
  }

  wind::ProbePath path;
  std::shared_ptr<control::Trajectory> trajectory;
  if (cl.Given("follow")) {
    trajectory = control::MakeTrajectory(config.reference.base, "base_trajectory");
    path = [trajectory](double t) {
      const control::TrajectorySample s = trajectory->Sample(t);
      return wind::ProbeState{s.p, s.v};
    };
  } else {
    Eigen::Vector3d p = config.vehicle.world.initial_position;
    if (!at.empty()) {
      try {
        p = ParseVec3(at);
      } catch (const std::invalid_argument&) {
        throw InputError("deltabench wind --at '" + at +
                         "': expected three comma-separated numbers");
      }
    }
    path = wind::FixedPoint(p);
  }
  std::unique_ptr<wind::EpisodeWind> field;
  try {
    field = wind::MakeWindField(ResolveWindConfig(config), physics_dt, config.episode.seed);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const auto steps = static_cast<std::int64_t>(std::llround(duration / physics_dt));
  const std::vector<wind::WindSample> series =
      wind::RecordWind(*field, physics_dt, steps, path, every);

  std::ostringstream text;
  text << "# deltabench wind realisation: config " << config_path << ", seed "
       << config.episode.seed << ", dt " << FormatDouble(dt) << " s, duration "
       << FormatDouble(duration) << " s, probe "
       << (cl.Given("follow") ? "base_trajectory" : "fixed") << "\n";
  for (const auto& [key, value] : ParamTable::Scenario().Dump(config)) {
    if (key.rfind("wind.", 0) == 0) text << "# " << key << " = " << value << "\n";
  }
  wind::WriteWindCsv(text, series);
  const std::filesystem::path parent = std::filesystem::path(out_path).parent_path();
  if (!parent.empty()) PrepareOutputDir(parent.string());
  WriteFileAtomic(out_path, text.str());
  out << "wrote " << series.size() << " samples to " << out_path << "\n";
  return kExitOk;
}

}  // namespace deltabench::bench
