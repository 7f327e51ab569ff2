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

/// A table row that is not a built-in controller as it ships: a controller with overrides
/// (an ablation step, e.g. ndob_hpf_plus with one extra off).
struct ControllerVariant {
  std::string label;              ///< the row's name
  std::string controller;         ///< controller.name
  std::vector<std::string> sets;  ///< "key=value" on top of the case's
};

struct Experiment {
  std::string id;      ///< "exp1_disturbance_rejection" (directory name)
  std::string title;   ///< "Experiment 1: disturbance rejection"
  std::string config;  ///< scenario file
  /// The rows: controller names, or labels of `variants`
  std::vector<std::string> controllers;
  std::vector<ExperimentCase> cases;
  std::vector<std::string> metrics;        ///< two metrics of MetricList
  std::vector<std::string> metric_labels;  ///< their column names ("RMSE", "max")
  std::vector<ControllerVariant> variants;  ///< rows of `controllers` that are variants
  /// Non-empty: an attribution table of the first metric, one step per row of
  /// `controllers` (this text names what the row adds to the one before), each row paired
  /// with the previous one on the same episodes.
  std::vector<std::string> attribution;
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
