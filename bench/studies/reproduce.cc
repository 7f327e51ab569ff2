#include "bench/studies/reproduce.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ostream>
#include <sstream>

#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/io/plot.h"
#include "bench/montecarlo/mpi_batch.h"
#include "bench/stats/stats.h"
#include "bench/studies/sweep.h"
#include "control/controller_factory.h"

namespace deltabench::bench {

std::vector<Experiment> ReferenceExperiments() {
  // id, title, scenario, controllers, cases, the two metrics and their column labels
  std::vector<Experiment> e = {
      {"exp1_disturbance_rejection",
       "Experiment 1: disturbance rejection (hover while the arm moves a payload)",
       "configs/hover_arm_payload.ini",
       {"px4", "reference_outer", "ndob", "ndob_hpf", "ndob_hpf_plus, torque ff only",
        "ndob_hpf_plus", "ndob, commanded attitude", "ndob_hpf, commanded attitude",
        "px4, inertia torque scale", "ndob_hpf, inertia torque scale"},
       {{"5 cm/s, 200 g", {"payload.mass=0.2", "effector_trajectory.v_max=0.05"}},
        {"5 cm/s, 400 g", {"payload.mass=0.4", "effector_trajectory.v_max=0.05"}},
        {"10 cm/s, 400 g", {"payload.mass=0.4", "effector_trajectory.v_max=0.1"}}},
       {"base_rmse", "base_max_error"},
       {"RMSE", "max"},
       {{"ndob_hpf_plus, torque ff only",
         "ndob_hpf_plus",
         {"reference_method.weight_moment_feedforward=false"}},
        // the readings the study leaves open (docs/model.md §5, §7)
        {"ndob, commanded attitude", "ndob", {"reference_method.ndob_attitude=commanded"}},
        {"ndob_hpf, commanded attitude", "ndob_hpf", {"reference_method.ndob_attitude=commanded"}},
        {"px4, inertia torque scale", "px4", {"rate_loop.torque_scale=inertia"}},
        {"ndob_hpf, inertia torque scale", "ndob_hpf", {"rate_loop.torque_scale=inertia"}}},
       {{"",
         {{"px4", "px4: PX4's cascade and hover-thrust estimator (the baseline)"},
          {"reference_outer", "the reference outer loop and flatness map, no estimate"},
          {"ndob", "+ the NDOB (f_low)"},
          {"ndob_hpf", "+ the high-passed end-effector force (f_high): the study's method"},
          {"ndob_hpf_plus, torque ff only", "+ the torque feed-forward of f_high's moment (extra)"},
          {"ndob_hpf_plus", "+ the weight-moment feed-forward (extra)"}}},
        {"the NDOB's attitude read as the commanded one (reference_method.ndob_attitude=commanded)",
         {{"reference_outer", "the reference outer loop and flatness map, no estimate"},
          {"ndob, commanded attitude", "+ the NDOB (f_low), commanded attitude"},
          {"ndob_hpf, commanded attitude", "+ f_high: the study's method, commanded attitude"}}}}},
      {"exp2_trajectory_compensation",
       "Experiment 2: trajectory compensation in wind (figure-eight, 200 g)",
       "configs/figure_eight_wind.ini",
       {"px4", "ndob", "ndob_hpf"},
       {{"figure-eight 1.5 m/s, 200 g, wind", {"payload.mass=0.2"}}},
       {"base_rmse", "ee_rmse"},
       {"vehicle RMSE", "end-effector RMSE"},
       {},
       {}},
      {"exp3_ee_stabilisation",
       "Experiment 3: end-effector stabilisation (base circles, end-effector holds)",
       "configs/ee_stabilisation.ini",
       {"px4", "eso", "ndob_hpf", "px4, planned compensation", "eso, planned compensation",
        "ndob_hpf, planned compensation"},
       {},
       {"ee_rmse", "ee_std"},
       {"RMSE", "std"},
       // the arm's compensation read as the planned base path (docs/model.md §6)
       {{"px4, planned compensation", "px4", {"arm_control.compensation=planned"}},
        {"eso, planned compensation", "eso", {"arm_control.compensation=planned"}},
        {"ndob_hpf, planned compensation", "ndob_hpf", {"arm_control.compensation=planned"}}},
       {}}};
  for (const double d : {0.08, 0.12}) {
    for (const double v : {0.01, 0.05}) {
      std::ostringstream label;
      label << d << " m, " << v * 100.0 << " cm/s";
      const std::string r = FormatDouble(d / 2.0);
      // the hold point below the circle's centre at z_A = -0.116 m, the arm starting there
      // (configs/ee_stabilisation.ini; q from deltabench kin --ik -r,0,-0.116)
      const std::string q = d < 0.1 ? "0.788173764,0.178189933,0.178189933"
                                    : "1.002448194,0.142663877,0.142663877";
      e[2].cases.push_back({label.str(),
                            {"base_trajectory.radius=" + r, "base_trajectory.centre=-" + r + ",0,1",
                             "base_trajectory.speed=" + FormatDouble(v),
                             "effector_trajectory.centre=-" + r + ",0,0.844",
                             "arm.q_initial=" + q}});
    }
  }
  return e;
}

namespace {

// The index of row `label` among `controllers` (npos when it is not flown).
std::size_t RowIndex(const std::vector<std::string>& controllers, const std::string& label) {
  const auto it = std::find(controllers.begin(), controllers.end(), label);
  return it == controllers.end() ? std::string::npos
                                 : static_cast<std::size_t>(it - controllers.begin());
}

// An attribution table: for each case, each step of `chain` paired with the step before
// it on the same episodes (the first metric), the error and the change with CIs. Empty
// when a row of the chain is not flown.
std::string AttributionTable(const Experiment& e, const AttributionChain& chain,
                             const std::vector<std::string>& controllers,
                             const std::vector<CellResult>& results, std::uint64_t seed) {
  const std::string& metric = e.metrics[0];
  const MetricDisplay d = DisplayOf(metric);
  const std::size_t rows_per_case = controllers.size();
  std::vector<std::size_t> index;
  for (const AttributionStep& step : chain.steps) {
    index.push_back(RowIndex(controllers, step.row));
    if (index.back() == std::string::npos) return "";
  }
  std::vector<std::vector<std::string>> rows;
  CompareOptions co;
  co.seed = seed;
  for (std::size_t c = 0; c < e.cases.size(); ++c) {
    for (std::size_t k = 0; k < chain.steps.size(); ++k) {
      const CellResult& cell = results[c * rows_per_case + index[k]];
      std::string error;
      for (const auto& [name, s] : cell.summary.metrics) {
        if (name == metric) error = FormatMetric(s, d);
      }
      std::vector<std::string> row = {k == 0 ? e.cases[c].label : "", chain.steps[k].row,
                                      chain.steps[k].adds, error};
      if (k == 0) {
        row.insert(row.end(), {"", "", ""});
      } else {
        const CellResult& before = results[c * rows_per_case + index[k - 1]];
        const PairedComparison p =
            Compare(before.table.OkValues(metric), cell.table.OkValues(metric), co);
        // change = after - before: the negated mean(a - b) and its interval
        row.push_back(FormatMeanCI(-p.mean_difference * d.scale,
                                   {-p.difference_ci.hi * d.scale, -p.difference_ci.lo * d.scale,
                                    p.difference_ci.level},
                                   3));
        row.push_back(FormatPercentCI(-p.relative_improvement,
                                      {-p.relative_ci.hi, -p.relative_ci.lo, p.relative_ci.level}));
        row.push_back(FormatP(p.wilcoxon.p_value));
      }
      rows.push_back(row);
    }
  }
  std::ostringstream s;
  s << "\nAttribution" << (chain.title.empty() ? "" : ", " + chain.title) << " (" << d.label << " ["
    << d.unit
    << "]): each row adds one component to the row above it and is paired with it on the same "
       "episodes; change = mean(row) - mean(row above) [95 % paired Student-t CI], relative "
       "change = mean(row)/mean(row above) - 1 [95 % paired-bootstrap CI], Wilcoxon "
       "signed-rank p.\n\n"
    << TextTable({"case", "row", "adds", d.label + " [" + d.unit + "]", "change [" + d.unit + "]",
                  "relative change [%]", "Wilcoxon p"},
                 rows);
  return s.str();
}

bool Selected(const ReproduceOptions& reproduce, std::size_t x) {
  return reproduce.only.empty() || std::find(reproduce.only.begin(), reproduce.only.end(),
                                             static_cast<int>(x) + 1) != reproduce.only.end();
}

// What every cell draws per episode: the as-built tolerances and --randomize.
std::vector<std::string> Randomisation(const ReproduceOptions& reproduce) {
  std::vector<std::string> r = AsBuiltRandomisations();
  r.insert(r.end(), reproduce.randomize.begin(), reproduce.randomize.end());
  return r;
}

// The options checked, and every selected experiment's scenario with the --set overrides,
// before the directory is locked (and so created).
void CheckReproduce(const ReproduceOptions& reproduce, const BatchOptions& options,
                    const std::vector<Experiment>& all) {
  for (const int k : reproduce.only) {
    if (k < 1 || k > static_cast<int>(all.size())) {
      throw InputError("--only " + std::to_string(k) + ": expected experiment numbers 1 to " +
                       std::to_string(all.size()));
    }
  }
  for (std::size_t x = 0; x < all.size(); ++x) {
    if (Selected(reproduce, x)) {
      (void)LoadBatchScenario(all[x].config, reproduce.sets, Randomisation(reproduce));
    }
  }
  if (options.episodes < 1 || options.episodes > kMaxEpisodes) {
    throw InputError("--episodes " + std::to_string(options.episodes) +
                     ": expected an integer in [1, " + std::to_string(kMaxEpisodes) + "]");
  }
}

// A row's controller and overrides: a variant's, or the controller of that name.
ControllerVariant RowOf(const Experiment& e, const std::string& label) {
  for (const ControllerVariant& v : e.variants) {
    if (v.label == label) return v;
  }
  return ControllerVariant{label, label, {}};
}

// The cells of an experiment: every case with every row of `controllers`.
std::vector<CellSpec> ExperimentCells(const Experiment& e,
                                      const std::vector<std::string>& controllers) {
  std::vector<CellSpec> cells;
  for (std::size_t c = 0; c < e.cases.size(); ++c) {
    for (const std::string& ctrl : controllers) {
      CellSpec s;
      s.labels = {{"case", e.cases[c].label}, {"controller.name", ctrl}};
      const ControllerVariant row = RowOf(e, ctrl);
      s.sets = e.cases[c].sets;
      s.sets.push_back("controller.name=" + row.controller);
      s.sets.insert(s.sets.end(), row.sets.begin(), row.sets.end());
      std::string dir = ctrl;
      for (char& ch : dir) {
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') ch = '_';
      }
      s.dir_name = "case" + std::to_string(c + 1) + "_" + dir;
      cells.push_back(s);
    }
  }
  return cells;
}

// "  ROW, CASE: N of M episodes failed (STATUS N ...)\n", empty when none failed.
std::string FailedLine(const std::string& row, const std::string& case_label, const CellResult& r) {
  if (r.summary.failures == 0) return "";
  std::string line = "  " + row + ", " + case_label + ": " + std::to_string(r.summary.failures) +
                     " of " + std::to_string(r.summary.episodes) + " episodes failed (";
  for (const auto& [status, n] : r.summary.status_counts) {
    if (status != "ok") line += status + " " + std::to_string(n) + " ";
  }
  line.back() = ')';
  return line + "\n";
}

// The results table (one row per controller, the metrics of every case) with the failed
// episodes listed under it.
std::string ResultsTable(const Experiment& e, const std::vector<std::string>& controllers,
                         const std::vector<CellResult>& results, std::int64_t episodes) {
  std::vector<std::string> header = {"controller"};
  for (const ExperimentCase& c : e.cases) {
    for (std::size_t m = 0; m < e.metrics.size(); ++m) {
      header.push_back(m == 0 ? c.label + ": " + e.metric_labels[m] : e.metric_labels[m]);
    }
  }
  std::vector<std::vector<std::string>> rows;
  std::string failures;
  for (std::size_t k = 0; k < controllers.size(); ++k) {
    std::vector<std::string> row = {controllers[k]};
    for (std::size_t c = 0; c < e.cases.size(); ++c) {
      const CellResult& r = results[c * controllers.size() + k];
      for (const std::string& metric : e.metrics) {
        for (const auto& [name, s] : r.summary.metrics) {
          if (name == metric) row.push_back(FormatMetric(s, DisplayOf(metric)));
        }
      }
      failures += FailedLine(controllers[k], e.cases[c].label, r);
    }
    rows.push_back(row);
  }
  std::string units;
  for (std::size_t m = 0; m < e.metrics.size(); ++m) {
    units += (m ? ", " : "") + e.metric_labels[m] + " = " + DisplayOf(e.metrics[m]).label + " [" +
             DisplayOf(e.metrics[m]).unit + "]";
  }
  std::string text = units + "; mean [95 % CI], " + std::to_string(episodes) +
                     " episodes per cell.\n\n" + TextTable(header, rows);
  if (!failures.empty()) text += "\nFailed episodes (not in the means):\n" + failures;
  return text;
}

// Each controller paired with the first on the same episodes, per case; empty when there
// is no pair.
std::string PairedTable(const Experiment& e, const std::vector<CellResult>& results,
                        std::uint64_t seed) {
  const std::vector<PairedRow> paired =
      PairedComparisons(results, "controller.name", e.metrics, seed);
  if (paired.empty()) return "";
  std::vector<std::vector<std::string>> prow;
  for (const PairedRow& p : paired) {
    const PairedComparison& c = p.result;
    prow.push_back({p.group.empty() ? "" : p.group[0].second, p.candidate + " vs " + p.baseline,
                    DisplayOf(p.metric).label,
                    FormatPercentCI(c.relative_improvement, c.relative_ci),
                    FormatP(c.wilcoxon.p_value)});
  }
  return "\nPaired on the same episodes: improvement = 1 - mean(candidate)/mean(baseline) "
         "[95 % bootstrap CI], Wilcoxon signed-rank p.\n\n" +
         TextTable({"case", "comparison", "metric", "improvement [%]", "Wilcoxon p"}, prow);
}

// One plot per metric: metric vs case, one line per controller.
void WriteExperimentPlots(const Experiment& e, const std::vector<std::string>& controllers,
                          const std::vector<CellResult>& results, const std::string& out_dir,
                          std::int64_t episodes, std::ostream& out) {
  if (!GnuplotAvailable()) {
    out << "plots skipped: gnuplot is not installed (apt-get install gnuplot-nox)\n";
    return;
  }
  for (const std::string& metric : e.metrics) {
    const MetricDisplay d = DisplayOf(metric);
    PlotSpec spec;
    spec.title = e.title;
    spec.note = "mean with 95 % CI of the mean, " + std::to_string(episodes) +
                " episodes per point, common random numbers";
    spec.x_label = "case";
    spec.y_label = d.label + " [" + d.unit + "]";
    spec.empty_text = "no cell has a value: every flight failed (see reproduce.md)";
    for (const ExperimentCase& c : e.cases) spec.x_categories.push_back(c.label);
    for (std::size_t k = 0; k < controllers.size(); ++k) {
      PlotSeries s;
      s.label = controllers[k];
      for (std::size_t c = 0; c < e.cases.size(); ++c) {
        for (const auto& [name, sum] : results[c * controllers.size() + k].summary.metrics) {
          if (name != metric) continue;
          s.x.push_back(static_cast<double>(c));
          s.y.push_back(sum.mean * d.scale);
          s.lo.push_back(sum.mean_ci.lo * d.scale);
          s.hi.push_back(sum.mean_ci.hi * d.scale);
        }
      }
      spec.series.push_back(s);
    }
    const std::string path = out_dir + "/" + e.id + "_" + metric + ".png";
    if (WritePlot(spec, path)) out << "wrote " << path << "\n";
  }
}

// Runs one experiment with the rows of it that are `available` and returns its section of
// reproduce.md (also printed); writes its plots.
std::string RunExperiment(const Experiment& e, const std::vector<std::string>& available,
                          const ReproduceOptions& reproduce, const std::string& out_dir,
                          const BatchOptions& options, std::ostream& out) {
  std::vector<std::string> controllers;
  std::vector<std::string> missing;
  for (const std::string& c : e.controllers) {
    const std::string name = RowOf(e, c).controller;
    (std::find(available.begin(), available.end(), name) != available.end() ? controllers : missing)
        .push_back(c);
  }
  std::ostringstream section;
  section << "\n## " << e.title << "\n\n";
  if (!missing.empty()) {
    section << "Controllers not built in, skipped:";
    for (const std::string& m : missing) section << " " << m;
    section << "\n\n";
  }
  if (controllers.empty()) {
    out << section.str();
    return section.str();
  }
  out << "\n" << e.title << " (" << e.config << ")\n" << std::flush;
  const std::vector<CellResult> results =
      RunCells(e.config, reproduce.sets, Randomisation(reproduce), ExperimentCells(e, controllers),
               out_dir + "/" + e.id, options);
  if (const std::string lost = LostCellsText(results); !lost.empty()) {
    throw std::runtime_error(lost.substr(0, lost.size() - 1));  // exit 1, no table written
  }
  section << ResultsTable(e, controllers, results, options.episodes)
          << PairedTable(e, results, options.seed);
  for (const AttributionChain& chain : e.attribution) {
    section << AttributionTable(e, chain, controllers, results, options.seed);
  }
  for (const ControllerVariant& v : e.variants) {
    section << "\n" << v.label << " = " << v.controller;
    for (const std::string& set : v.sets) section << " with " << set;
    section << "\n";
  }
  out << section.str() << std::flush;
  WriteExperimentPlots(e, controllers, results, out_dir, options.episodes, out);
  return section.str();
}

}  // namespace

std::int64_t ReproduceFlights(const ReproduceOptions& reproduce, std::int64_t episodes) {
  const std::vector<Experiment> all = ReferenceExperiments();
  const std::vector<std::string> available = control::ControllerNames();
  std::int64_t flights = 0;
  for (std::size_t x = 0; x < all.size(); ++x) {
    if (!Selected(reproduce, x)) continue;
    std::int64_t rows = 0;
    for (const std::string& c : all[x].controllers) {
      const std::string name = RowOf(all[x], c).controller;
      rows += std::find(available.begin(), available.end(), name) != available.end() ? 1 : 0;
    }
    flights += rows * static_cast<std::int64_t>(all[x].cases.size()) * episodes;
    if (reproduce.budget) flights += BudgetFlights(all[x], reproduce, available, episodes);
  }
  return flights;
}

int RunReproduce(const ReproduceOptions& reproduce, const std::string& out_dir,
                 const BatchOptions& options, std::ostream& out) {
  if (MpiLaunchRanks() > 1) {  // one MPI pass per process; the experiments are three passes
    throw InputError(
        "deltabench reproduce does not run over MPI ranks: run it in one process "
        "per node, or each experiment's sweep under mpirun");
  }
  const std::vector<Experiment> all = ReferenceExperiments();
  const std::vector<std::string> available = control::ControllerNames();
  CheckReproduce(reproduce, options, all);
  const std::int64_t flights = ReproduceFlights(reproduce, options.episodes);
  const auto lock = LockOutputDir(out_dir, OutputKind::kReproduce, "reproduce");
  WriteStartManifest(out_dir, OutputKind::kReproduce, options.command_line);  // the kind first
  out << "reproduce: " << flights << " flights (" << options.episodes << " episodes per cell"
      << (reproduce.budget ? ", with the error budgets" : "") << ")\n";
  const std::vector<std::string> randomize = Randomisation(reproduce);
  std::ostringstream md;
  md << "# The reference study's experiments (docs/model.md §7), regenerated\n\n"
     << options.episodes << " episodes per cell, master seed " << options.seed
     << "; the same episodes (wind, noise, draws) for every controller and case. Each value is "
        "the mean over the episodes that ran to their end, with its 95 % confidence interval "
        "(Student t); errors in mm.\n";
  if (!randomize.empty()) {
    md << "\nEvery cell draws per episode (common random numbers):";
    for (const std::string& r : randomize) md << " " << r;
    md << "\n";
  }
  for (std::size_t x = 0; x < all.size(); ++x) {
    if (Selected(reproduce, x)) {
      md << RunExperiment(all[x], available, reproduce, out_dir, options, out);
    }
  }
  WriteFileAtomic(out_dir + "/reproduce.md", md.str());
  out << "\nwrote " << out_dir << "/reproduce.md\n";
  if (reproduce.budget) {
    std::ostringstream budget;
    budget << "# Error budgets of the reference study's experiments 1 and 3\n\n"
           << options.episodes << " episodes per cell, master seed " << options.seed
           << "; every row on the same episodes as its full model. docs/validation.md reads "
              "them.\n";
    for (std::size_t x = 0; x < all.size(); ++x) {
      if (Selected(reproduce, x)) {
        budget << RunReproduceBudget(all[x], reproduce, available, out_dir, options, out);
      }
    }
    WriteFileAtomic(out_dir + "/budget.md", budget.str());
    out << "\nwrote " << out_dir << "/budget.md\n";
  }
  WriteKindManifest(out_dir, OutputKind::kReproduce, options.command_line);  // whole
  return kExitOk;
}

}  // namespace deltabench::bench
