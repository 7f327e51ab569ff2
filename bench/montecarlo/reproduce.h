#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "bench/montecarlo/batch.h"

/// The three experiments of the reference study (model.md §7) as Monte Carlo sweeps of
/// cases x controllers, printed in the study's layout: rows = controllers, column groups
/// = cases, each group the experiment's two metrics, as mean [95 % CI].
namespace deltabench::bench {

/// One column group: a case and the overrides that make it.
struct ExperimentCase {
  std::string label;              ///< "5 cm/s, 200 g"
  std::vector<std::string> sets;  ///< "key=value" on top of the experiment's config
};

struct Experiment {
  std::string id;      ///< "exp1_disturbance_rejection" (directory name)
  std::string title;   ///< "Experiment 1: disturbance rejection"
  std::string config;  ///< scenario file
  std::vector<std::string> controllers;
  std::vector<ExperimentCase> cases;
  std::vector<std::string> metrics;        ///< two metrics of MetricList
  std::vector<std::string> metric_labels;  ///< their column names ("RMSE", "max")
};

/// The experiments of model.md §7, in order.
std::vector<Experiment> ReferenceExperiments();

struct ReproduceOptions {
  std::vector<int> only;          ///< experiment numbers (1-based); empty: all
  std::vector<std::string> sets;  ///< applied to every experiment (e.g. a shorter duration)
};

/// Runs the experiments (controllers that are not built in are skipped and named), writes
/// OUT/<id>/cells/..., OUT/reproduce.md, OUT/<id>_<metric>.png, and prints each table to
/// `out`. Returns the exit code (0 when every table is complete).
int RunReproduce(const ReproduceOptions& reproduce, const std::string& out_dir,
                 const BatchOptions& options, std::ostream& out);

}  // namespace deltabench::bench
