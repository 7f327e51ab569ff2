#include "bench/studies/falsify_run.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/io/plot.h"
#include "bench/scenario/manifest.h"
#include "bench/scenario/plugin_library.h"
#include "bench/studies/sweep.h"
#include "common/number_text.h"

namespace deltabench::bench {
namespace {

// a word as the shell reads it back: bare when it is safe, else in single quotes
std::string ShellWord(const std::string& w) {
  bool safe = !w.empty();
  for (char c : w) {
    safe = safe && (std::isalnum(static_cast<unsigned char>(c)) ||
                    std::string("-_./=:,+@%").find(c) != std::string::npos);
  }
  if (safe) return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// one row of a design table: its values by column name
struct Row {
  std::vector<std::pair<std::string, std::string>> drawn;  // every drawn column, as text
  std::string status;
  std::string reason;
  double value{std::numeric_limits<double>::quiet_NaN()};
  std::uint64_t seed{0};
};

// The searched dimensions of `spec`, its options checked (InputError for bad input, nothing
// written) and its corners checked against the scenario; *so: the options with the
// objective's sense.
std::vector<SearchDim> CheckFalsify(const AnalysisContext& context, const FalsifySpec& spec,
                                    SearchOptions* so) {
  RequireOneProcess();
  if (spec.search.empty()) throw OptionError("search", ": give at least one (KEY=LO:HI)");
  for (std::size_t i = 0; i < spec.search.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (spec.search[i].key.key() == spec.search[j].key.key()) {
        throw InputError(spec.search[i].origin + ": " + spec.search[i].key.key() +
                         " is searched twice");
      }
    }
  }
  std::vector<SearchDim> dims;
  EpisodeDesign probe;
  probe.kind = "falsify corners";
  std::vector<double> lo, hi;
  for (const BoundedKey& b : spec.search) {
    dims.push_back({b.key.key(), b.lo, b.hi});
    probe.keys.push_back(b.key);
    lo.push_back(b.lo);
    hi.push_back(b.hi);
  }
  probe.values = {lo, hi};
  probe.seeds = {0, 0};
  *so = spec.options;
  so->maximize = spec.objective.maximize;
  try {
    ValidateSearch(dims, *so);
  } catch (const std::invalid_argument& e) {
    throw OptionError(e, "falsify: ");
  }
  AddFixedColumns(context, &probe);
  CheckDesign(context, probe);
  return dims;
}

// The search: each round's points flown as one design batch (OUT/rounds/NNN) with the
// episode seed `seed`; *rows: every evaluation's row, by history index.
SearchResult SearchWorstCase(const AnalysisContext& context, const FalsifySpec& spec,
                             const std::vector<SearchDim>& dims, const SearchOptions& so,
                             const std::string& out_dir, std::uint64_t seed,
                             std::vector<Row>* rows) {
  const auto evaluate = [&](const std::vector<std::vector<double>>& points, int round) {
    auto design = std::make_shared<EpisodeDesign>();
    design->kind = "falsify round " + std::to_string(round);
    for (const BoundedKey& b : spec.search) design->keys.push_back(b.key);
    design->values = points;
    design->seeds.assign(points.size(), seed);
    AddFixedColumns(context, design.get());
    const DesignBatch batch = RunDesign(context, design, RoundDir(out_dir, round, 3), false);
    RequireComplete(batch);
    const std::vector<double> v = batch.table.OkValues(spec.objective.metric);
    std::vector<SearchOutcome> outcomes;
    for (std::size_t i = 0; i < points.size(); ++i) {
      Row r;
      for (std::size_t k = 0; k < batch.table.drawn_keys.size(); ++k) {
        r.drawn.emplace_back(batch.table.drawn_keys[k], batch.table.drawn[k][i]);
      }
      r.status = batch.table.status[i];
      r.reason = batch.table.reason[i];
      r.value = v[i];
      r.seed = batch.table.seed[i];
      rows->push_back(r);
      outcomes.push_back({v[i], r.status != "ok"});
    }
    return outcomes;
  };
  SearchResult result = Falsify(dims, so, evaluate);
  if (result.best < 0 || static_cast<std::size_t>(result.best) >= rows->size()) {
    throw std::runtime_error("falsify: the search evaluated no point");
  }
  return result;
}

// the worst case found, as the files and the summary say it
struct WorstCase {
  const SearchEvaluation* best{nullptr};
  const Row* row{nullptr};
  std::vector<std::string> events;  // its disturbances as an event script
  std::string replay;               // the `run` command that flies it again
  std::string outcome;              // "base_max_error = 0.1 m" or "the flight failed: ..."
  std::string where;                // "gust.amplitude = 3, ..."
};

// The worst case as `run` flies it: the scenario keys as --set, the disturbances as events.
WorstCase DescribeWorstCase(const AnalysisContext& context, const FalsifySpec& spec,
                            const std::vector<SearchDim>& dims, const SearchResult& result,
                            const std::vector<Row>& rows, const std::vector<std::string>& sets,
                            const std::string& out_dir) {
  WorstCase w;
  w.best = &result.history[static_cast<std::size_t>(result.best)];
  w.row = &rows[static_cast<std::size_t>(result.best)];
  const Row& worst = *w.row;
  std::vector<std::pair<std::string, double>> disturbance;
  std::vector<std::string> replay_sets;
  for (const auto& [key, text] : worst.drawn) {
    bool is_disturbance = false;
    for (const std::string& d : DesignKey::DisturbanceKeys())
      is_disturbance = is_disturbance || d == key;
    if (is_disturbance) {
      disturbance.emplace_back(key, ParseNumber(text));
    } else {
      replay_sets.push_back(key + "=" + text);
    }
  }
  w.events = DisturbanceEvents(disturbance);
  w.replay = "deltabench run " + ShellWord(context.config_path);
  for (const std::string& s : sets) w.replay += " --set " + ShellWord(s);
  for (const std::string& s : replay_sets) w.replay += " --set " + ShellWord(s);
  w.replay += " --seed " + std::to_string(worst.seed);
  if (!w.events.empty()) w.replay += " --script " + ShellWord(out_dir + "/worst_case.events");
  const MetricDisplay disp = DisplayOf(spec.objective.metric);
  char value_text[96];
  std::snprintf(value_text, sizeof value_text, "%.6g %s", worst.value * disp.scale,
                disp.unit.c_str());
  w.outcome = worst.status == "ok"
                  ? spec.objective.metric + " = " + value_text
                  : "the flight failed: " + worst.status + " (" + worst.reason + ")";
  for (std::size_t k = 0; k < dims.size(); ++k) {
    w.where += (k ? ", " : "") + dims[k].name + " = " + FormatShort(w.best->x[k]);
  }
  return w;
}

// OUT/worst_case.events (the event script, its replay command in the comments)
std::string WorstCaseScript(const FalsifySpec& spec, const SearchResult& result,
                            const WorstCase& w) {
  std::string script = "# worst case of " + std::string(spec.objective.maximize ? "max:" : "min:") +
                       spec.objective.metric + " found by deltabench falsify (evaluation " +
                       std::to_string(w.best->index) + " of " +
                       std::to_string(result.history.size()) + "): " + w.outcome + "\n# " +
                       w.where + "\n# replay: " + w.replay + "\n";
  for (const std::string& e : w.events) script += e + "\n";
  return script;
}

// OUT/worst_case.json: its values, seed, metric, status and the replay command
nlohmann::ordered_json WorstCaseJson(const FalsifySpec& spec, const WorstCase& w) {
  const Row& worst = *w.row;
  nlohmann::ordered_json j;
  j["evaluation"] = w.best->index;
  nlohmann::ordered_json values = nlohmann::ordered_json::object();
  for (const auto& [key, text] : worst.drawn) values[key] = text;
  j["values"] = values;
  j["events"] = w.events;
  j["seed"] = worst.seed;
  j["metric"] = spec.objective.metric;
  j["value"] =
      std::isfinite(worst.value) ? nlohmann::ordered_json(worst.value) : nlohmann::ordered_json();
  j["status"] = worst.status;
  j["reason"] = worst.reason;
  j["replay"] = w.replay;
  return j;
}

// OUT/history.png: every evaluation's value by stage and the worst so far (nothing when no
// evaluation has a value)
void WriteHistoryPlot(const AnalysisContext& context, const FalsifySpec& spec,
                      const SearchOptions& so, const SearchResult& result,
                      const std::string& summary, const std::string& path) {
  const MetricDisplay disp = DisplayOf(spec.objective.metric);
  PlotSpec plot;
  plot.title = "Falsification: " + disp.label + ", " +
               ControllerDisplayName(context.scenario.config) + ", " +
               context.scenario.config.episode.name;
  plot.x_label = "evaluation";
  plot.y_label = disp.label + " [" + disp.unit + "]";
  plot.note = summary;
  plot.key_inside = true;
  PlotSeries explore{
      "space-filling stage (Sobol points)", {}, {}, {}, {}, PlotSeries::Style::kPoints};
  PlotSeries local{
      "local searches (" + so.algorithm + ")", {}, {}, {}, {}, PlotSeries::Style::kPoints};
  PlotSeries running{spec.objective.maximize ? "worst so far (max)" : "worst so far (min)",
                     {},
                     {},
                     {},
                     {},
                     PlotSeries::Style::kSteps};
  double so_far = std::numeric_limits<double>::quiet_NaN();
  for (const SearchEvaluation& e : result.history) {
    if (e.failed || !std::isfinite(e.value)) continue;  // a failure has no value to draw
    const double y = e.value * disp.scale;
    PlotSeries& stage = e.stage == 0 ? explore : local;
    stage.x.push_back(static_cast<double>(e.index));
    stage.y.push_back(y);
    if (!std::isfinite(so_far) || (spec.objective.maximize ? y > so_far : y < so_far)) so_far = y;
    running.x.push_back(static_cast<double>(e.index));
    running.y.push_back(so_far);
  }
  for (PlotSeries* p : {&explore, &local, &running}) {
    p->lo = p->y;
    p->hi = p->y;
  }
  plot.series = {explore, local, running};
  if (!running.x.empty()) WritePlot(plot, path);
}

// OUT/manifest.json: the scenario's manifest and the search's settings and ending
nlohmann::ordered_json FalsifyManifest(const AnalysisContext& context, const FalsifySpec& spec,
                                       const SearchOptions& so, const SearchResult& result,
                                       std::uint64_t seed) {
  nlohmann::ordered_json j =
      Manifest(context.scenario.config, context.config_path, context.options.command_line,
               "falsify");
  nlohmann::ordered_json f;
  nlohmann::ordered_json bounds = nlohmann::ordered_json::object();
  for (const BoundedKey& b : spec.search) bounds[b.key.key()] = {b.lo, b.hi};
  f["search"] = bounds;
  f["objective"] = std::string(spec.objective.maximize ? "max:" : "min:") + spec.objective.metric;
  f["budget"] = so.budget;
  f["algorithm"] = so.algorithm;
  f["starts"] = so.starts;
  f["explore_fraction"] = so.explore_fraction;
  f["stop_on_failure"] = so.stop_on_failure;
  f["threshold"] =
      std::isfinite(so.threshold) ? nlohmann::ordered_json(so.threshold) : nlohmann::ordered_json();
  f["master_seed"] = context.options.seed;
  f["episode_seed"] = seed;
  f["evaluations"] = result.history.size();
  f["stop"] = result.stop_reason;
  j["falsify"] = f;
  j["complete"] = true;  // written last: the analysis is whole
  return j;
}

}  // namespace

int RunFalsify(const AnalysisContext& context, const FalsifySpec& spec, const std::string& out_dir,
               const std::vector<std::string>& sets, std::ostream& out) {
  SearchOptions so;
  const std::vector<SearchDim> dims = CheckFalsify(context, spec, &so);
  const auto lock = LockAnalysisDir(out_dir, OutputKind::kFalsify, context.options);
  const std::uint64_t seed = EpisodeSeed(context.options.seed, 0);
  std::vector<Row> rows;  // by history index
  const SearchResult result = SearchWorstCase(context, spec, dims, so, out_dir, seed, &rows);
  const WorstCase w = DescribeWorstCase(context, spec, dims, result, rows, sets, out_dir);

  WriteFileAtomic(out_dir + "/history.csv", SearchHistoryCsv(dims, result));
  WriteFileAtomic(out_dir + "/worst_case.events", WorstCaseScript(spec, result, w));
  WriteFileAtomic(out_dir + "/worst_case.json", WorstCaseJson(spec, w).dump(2) + "\n");

  std::int64_t failed = 0;
  for (const SearchEvaluation& e : result.history) failed += e.failed ? 1 : 0;
  const std::string summary =
      std::to_string(result.history.size()) + " of " + std::to_string(so.budget) +
      " evaluations (" + std::to_string(failed) + " failed flights), stop: " + result.stop_reason;
  const MetricDisplay disp = DisplayOf(spec.objective.metric);
  const std::string md =
      "# Falsification\n\nobjective: " + std::string(spec.objective.maximize ? "max " : "min ") +
      spec.objective.metric + " (" + disp.label + ")\n\n" + summary +
      "\n\nworst case (evaluation " + std::to_string(w.best->index) + "): " + w.where + "\n\n" +
      w.outcome + "\n\nreplay:\n\n    " + w.replay + "\n";
  WriteFileAtomic(out_dir + "/falsify.md", md);
  out << "falsify: " << summary << "\nworst case (evaluation " << w.best->index << "): " << w.where
      << "\n  " << w.outcome << "\nreplay:\n  " << w.replay << "\n";

  WriteHistoryPlot(context, spec, so, result, summary, out_dir + "/history.png");
  WriteFileAtomic(out_dir + "/manifest.json",
                  FalsifyManifest(context, spec, so, result, seed).dump(2) + "\n");
  return kExitOk;
}

}  // namespace deltabench::bench
