// deltabench demo: the default job of `make demo`, a small payload-mass x controller sweep.

#include <filesystem>
#include <ostream>
#include <string>
#include <system_error>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/io/errors.h"
#include "bench/io/output_dir.h"

namespace deltabench::bench {

int DemoCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    out << "usage: deltabench demo [--out DIR] [--episodes N] [--jobs J]\n\n"
           "The default job of `make demo`: the main job in miniature. A Monte Carlo sweep\n"
           "of payload mass (0, 0.2, 0.4 kg) x controller (px4, ndob, ndob_hpf) on the\n"
           "hover scenario (configs/hover_arm_payload.ini, 10 s episodes) with a random\n"
           "mean wind of 0-2 m/s from a random direction, N episodes per cell (default 16)\n"
           "on common random numbers. Prints the table and the paired comparisons and\n"
           "writes DIR (default out/demo): sweep.md, sweep.csv, paired.csv, the plots\n"
           "base_rmse.png ... and one batch directory per cell.\n";
    return kExitOk;
  }
  std::string out_dir = "out/demo";
  std::string episodes = "16";
  std::string jobs;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if ((a == "--out" || a == "--episodes" || a == "--jobs") && k + 1 < args.size()) {
      (a == "--out" ? out_dir : a == "--episodes" ? episodes : jobs) = args[++k];
    } else {
      throw InputError("deltabench demo: unknown argument '" + a +
                       "'; expected --out DIR, --episodes N or --jobs J");
    }
  }
  std::vector<std::string> sweep = {"configs/hover_arm_payload.ini",
                                    "--sweep",
                                    "payload.mass=0:0.2:0.4",
                                    "--sweep",
                                    "controller=px4,ndob,ndob_hpf",
                                    "--set",
                                    "episode.duration=10",
                                    "--randomize",
                                    "wind.speed=uniform(0, 2)",
                                    "--randomize",
                                    "wind.direction=uniform(0, 360)",
                                    "--metrics",
                                    "base_rmse,base_max_error",
                                    "--episodes",
                                    episodes,
                                    "--out",
                                    out_dir};
  if (!jobs.empty()) {
    sweep.push_back("--jobs");
    sweep.push_back(jobs);
  }
  // a demo is meant to be re-run: start from a clean directory (an earlier demo's sweep,
  // finished or cut short), once no other command is using it; the lock is held throughout
  std::shared_ptr<const OutputDirLock> lock;
  if (DetectOutputKind(out_dir) == OutputKind::kSweep) {
    lock = LockOutputDir(out_dir, OutputKind::kSweep, "demo");
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(out_dir, ec)) {
      if (entry.path().filename() != ".lock") std::filesystem::remove_all(entry.path(), ec);
    }
  }
  out << "deltabench demo: payload mass x controller on the hover scenario, " << episodes
      << " episodes per cell\n";
  return SweepCommand(sweep, out, err);
}

}  // namespace deltabench::bench
