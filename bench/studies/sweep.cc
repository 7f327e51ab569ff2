#include "bench/studies/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bench/episode/episode.h"
#include "bench/io/atomic_file.h"
#include "bench/io/errors.h"
#include "bench/montecarlo/mpi_batch.h"
#include "bench/scenario/ini.h"
#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario.h"

namespace deltabench::bench {
namespace {

std::string Sanitize(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '-' || c == '_' || c == '=';
    out += keep ? c : '_';
  }
  return out;
}

std::string Cell(double v) { return std::isfinite(v) ? FormatDouble(v) : std::string(); }

bool IsNumber(const std::string& s) {
  try {
    (void)ParseNumber(s);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

// The name a swept key is shown under: its short name where it has one ("controller").
std::string ShownKey(const std::string& key) { return ParamTable::Scenario().ShortName(key); }

std::string AxisLabel(const std::string& key) {
  const Param* p = ParamTable::Scenario().Find(key);
  if (p == nullptr) {
    const auto dot = key.rfind('.');
    if (dot != std::string::npos) p = ParamTable::Scenario().Find(key.substr(0, dot));
  }
  return p != nullptr && !p->unit.empty() ? ShownKey(key) + " [" + p->unit + "]" : ShownKey(key);
}

}  // namespace

std::string FormatPercentCI(double v, const Interval& ci) {
  return FormatMeanCI(100.0 * v, {100.0 * ci.lo, 100.0 * ci.hi, ci.level}, 3);
}

std::string FormatP(double p) {
  if (!std::isfinite(p)) return "nan";
  if (p < 1e-4) return "<1e-4";
  return FormatSignificant(p, 2);
}

std::string TextTable(const std::vector<std::string>& header,
                      const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(header.size(), 3);
  auto measure = [](const std::string& s) {
    // count UTF-8 code points, not bytes
    std::size_t n = 0;
    for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    return n;
  };
  for (std::size_t c = 0; c < header.size(); ++c) width[c] = std::max(width[c], measure(header[c]));
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size() && c < width.size(); ++c) width[c] = std::max(width[c], measure(r[c]));
  }
  std::ostringstream out;
  auto line = [&](const std::vector<std::string>& cells) {
    out << "|";
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string s = c < cells.size() ? cells[c] : "";
      out << " " << s << std::string(width[c] - measure(s), ' ') << " |";
    }
    out << "\n";
  };
  line(header);
  out << "|";
  for (const std::size_t w : width) out << std::string(w + 2, '-') << "|";
  out << "\n";
  for (const auto& r : rows) line(r);
  return out.str();
}

SweepAxis ParseSweepAxis(const std::string& text) {
  const std::string origin = "--sweep " + text;
  const IniEntry e = ParseOverride(text, "--sweep");
  const ParamRef ref = ParamRef::Resolve(e.key, origin);
  SweepAxis axis;
  axis.key = ref.key();
  if (e.value.empty()) throw InputError(origin + ": empty value list (expected key=v1,v2,... or key=a:step:b)");
  const std::vector<std::string> colon = [&] {
    std::vector<std::string> parts;
    std::stringstream ss(e.value);
    std::string p;
    while (std::getline(ss, p, ':')) parts.push_back(p);
    return parts;
  }();
  if (e.value.find(':') != std::string::npos && e.value.find(',') == std::string::npos) {
    if (!ref.numeric()) throw InputError(origin + ": a:step:b ranges need a numeric key");
    if (colon.size() != 3 || !IsNumber(colon[0]) || !IsNumber(colon[1]) || !IsNumber(colon[2])) {
      throw InputError(origin + ": expected the inclusive range a:step:b of three numbers");
    }
    const double a = ParseNumber(colon[0]);
    const double step = ParseNumber(colon[1]);
    const double b = ParseNumber(colon[2]);
    if (step == 0.0 || (b - a) / step < -1e-9) {
      throw InputError(origin + ": the range a:step:b is empty (step must be non-zero and lead from a to b)");
    }
    const double count = std::floor((b - a) / step + 1e-9);
    if (count > 10000.0) throw InputError(origin + ": more than 10000 values");
    for (int k = 0; k <= static_cast<int>(count); ++k) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.12g", a + step * k);  // 0.30000000000000004 -> 0.3
      axis.values.push_back(FormatDouble(std::strtod(buf, nullptr)));
    }
  } else {
    axis.values = SplitList(e.value);
  }
  ScenarioConfig scratch;
  std::set<std::string> seen;
  for (const std::string& v : axis.values) {
    if (v.empty()) throw InputError(origin + ": empty value in the list");
    if (!seen.insert(v).second) throw InputError(origin + ": value '" + v + "' listed twice");
    try {
      ref.Set(scratch, v);
    } catch (const std::invalid_argument&) {
      throw InputError(origin + ": value '" + v + "' is not accepted; expected " + ref.expected());
    }
  }
  axis.numeric = std::all_of(axis.values.begin(), axis.values.end(), IsNumber);
  return axis;
}

std::vector<CellSpec> GridCells(const std::vector<SweepAxis>& axes) {
  std::set<std::string> keys;
  for (const SweepAxis& a : axes) {
    if (!keys.insert(a.key).second) throw InputError("--sweep " + a.key + ": key swept twice");
  }
  std::vector<CellSpec> cells(1);
  for (const SweepAxis& a : axes) {
    std::vector<CellSpec> next;
    for (const CellSpec& c : cells) {
      for (const std::string& v : a.values) {
        CellSpec n = c;
        n.labels.emplace_back(a.key, v);
        n.sets.push_back(a.key + "=" + v);
        next.push_back(std::move(n));
      }
    }
    cells = std::move(next);
  }
  const int width = static_cast<int>(std::to_string(std::max<std::size_t>(cells.size(), 1) - 1).size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    std::string name = std::to_string(i);
    name.insert(0, static_cast<std::size_t>(std::max(3, width)) - std::min(name.size(), static_cast<std::size_t>(std::max(3, width))), '0');
    for (const auto& [k, v] : cells[i].labels) name += "_" + ShownKey(k) + "=" + v;
    cells[i].dir_name = Sanitize(name);
  }
  return cells;
}

MetricDisplay DisplayOf(const std::string& metric) {
  MetricDisplay d;
  d.label = MetricLabel(metric);
  d.unit = MetricUnit(metric);
  if (d.unit == "m") {
    d.unit = "mm";
    d.scale = 1e3;
  } else if (d.unit == "rad") {
    d.unit = "deg";
    d.scale = 180.0 / M_PI;
  }
  return d;
}

std::string FormatMetric(const Summary& s, const MetricDisplay& d) {
  return FormatMeanCI(s.mean * d.scale, {s.mean_ci.lo * d.scale, s.mean_ci.hi * d.scale, 0.95}, 3);
}

void ValidateMetricNames(const std::vector<std::string>& metrics, const std::string& option) {
  std::vector<std::string> names;
  for (const auto& [name, value] : MetricList(EpisodeMetrics{})) names.push_back(name);
  for (const std::string& m : metrics) {
    if (std::find(names.begin(), names.end(), m) == names.end()) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError(option + ": unknown metric '" + m + "' (expected one of: " + list + ")");
    }
  }
  if (metrics.empty()) throw InputError(option + ": no metric given");
}

std::vector<CellResult> RunCells(const std::string& config_path,
                                 const std::vector<std::string>& sets,
                                 const std::vector<std::string>& randomize,
                                 const std::vector<CellSpec>& cells, const std::string& out_dir,
                                 const BatchOptions& options,
                                 std::shared_ptr<const OutputDirLock>* lock, OutputKind kind) {
  BatchScenario base = LoadBatchScenario(config_path, sets, randomize);
  base.config.external_controller = options.external_controller;
  std::vector<BatchCell> batch;
  for (const CellSpec& spec : cells) {
    BatchCell c;
    c.scenario = base;
    c.out_dir = out_dir + "/cells/" + spec.dir_name;
    c.config_path = config_path;
    c.labels = spec.labels;
    for (const std::string& s : spec.sets) {
      const IniEntry e = ParseOverride(s, "--sweep");
      const ParamRef ref = ParamRef::Resolve(e.key, e.origin);
      if (base.randomizer.Has(ref.key())) {
        throw InputError("--sweep " + ref.key() +
                         ": the key is also randomised ([randomize] or --randomize); a key is "
                         "either swept or drawn");
      }
      try {
        ref.Set(c.scenario.config, e.value);
      } catch (const std::invalid_argument&) {
        throw InputError(e.origin + ": expected " + ref.expected());
      }
    }
    try {
      ValidateScenario(c.scenario.config);
    } catch (const InputError& e) {
      throw InputError("cell " + spec.dir_name + ": " + e.what());
    }
    batch.push_back(std::move(c));
  }
  if (lock != nullptr && MpiLaunchRank() == 0) {
    *lock = LockOutputDir(
        out_dir, kind,
        options.command_line.size() > 1 ? options.command_line[1] : std::string("sweep"));
  }
  BatchReport report;
  if (MpiLaunchRanks() > 1) {
    // every cell's episodes spread over the ranks in one pass; only rank 0 reads them back
    const MpiBatchResult mpi = RunBatchesMpi(batch, options);
    if (!mpi.root) return {};
    report = mpi.report;
  } else {
    report = RunBatches(batch, options);
  }
  std::vector<CellResult> results;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    CellResult r;
    r.spec = cells[i];
    r.dir = batch[i].out_dir;
    r.ran = i < report.cells.size() ? report.cells[i].ran : 0;
    r.lost = i < report.cells.size() ? report.cells[i].lost : 0;
    r.table = ReadEpisodeTable(r.dir + "/episodes.csv");
    r.summary = SummarizeTable(r.table);
    results.push_back(std::move(r));
  }
  return results;
}

std::string LostCellsText(const std::vector<CellResult>& cells) {
  std::string text;
  for (const CellResult& c : cells) {
    if (c.lost == 0) continue;
    text += c.dir + ": " + std::to_string(c.lost) + " of " + std::to_string(c.summary.episodes) +
            " episodes were lost to the bench or the machine (statuses killed / bench_error in "
            "its episodes.csv): run the same command with --resume to fly them again\n";
  }
  return text;
}

std::vector<PairedRow> PairedComparisons(const std::vector<CellResult>& cells,
                                         const std::string& compare_key,
                                         const std::vector<std::string>& metrics,
                                         std::uint64_t seed) {
  // group the cells by their other coordinates, in first-appearance order
  std::vector<std::vector<std::pair<std::string, std::string>>> groups;
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    std::vector<std::pair<std::string, std::string>> group;
    bool has_key = false;
    for (const auto& kv : cells[i].spec.labels) {
      if (kv.first == compare_key) {
        has_key = true;
      } else {
        group.push_back(kv);
      }
    }
    if (!has_key) continue;
    const auto it = std::find(groups.begin(), groups.end(), group);
    if (it == groups.end()) {
      groups.push_back(group);
      members.push_back({i});
    } else {
      members[static_cast<std::size_t>(it - groups.begin())].push_back(i);
    }
  }
  auto value_of = [&](const CellResult& c) {
    for (const auto& kv : c.spec.labels) {
      if (kv.first == compare_key) return kv.second;
    }
    return std::string();
  };
  std::vector<PairedRow> rows;
  CompareOptions co;
  co.seed = seed;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const CellResult& base = cells[members[g][0]];
    for (std::size_t k = 1; k < members[g].size(); ++k) {
      const CellResult& cand = cells[members[g][k]];
      if (base.table.index != cand.table.index) continue;  // not the same episodes
      for (const std::string& m : metrics) {
        PairedRow row;
        row.group = groups[g];
        row.baseline = value_of(base);
        row.candidate = value_of(cand);
        row.metric = m;
        row.result = Compare(base.table.OkValues(m), cand.table.OkValues(m), co);
        rows.push_back(std::move(row));
      }
    }
  }
  return rows;
}

namespace {

// The plots' x axis: the first numeric axis other than the compared one, else the first
// other axis, else the compared axis itself (categorical).
std::size_t PlotAxis(const std::vector<SweepAxis>& axes, const std::string& compare_key) {
  std::size_t x_axis = axes.size();
  for (std::size_t a = 0; a < axes.size() && x_axis == axes.size(); ++a) {
    if (axes[a].numeric && axes[a].key != compare_key) x_axis = a;
  }
  for (std::size_t a = 0; a < axes.size() && x_axis == axes.size(); ++a) {
    if (axes[a].key != compare_key) x_axis = a;
  }
  return x_axis == axes.size() ? 0 : x_axis;
}

void WriteSweepPlots(const std::vector<CellResult>& results, const std::vector<SweepAxis>& axes,
                     const SweepOptions& sweep, const std::string& out_dir, std::int64_t episodes,
                     std::ostream& out) {
  if (!GnuplotAvailable()) {
    out << "plots skipped: gnuplot is not installed (apt-get install gnuplot-nox)\n";
    return;
  }
  const SweepAxis& xa = axes[PlotAxis(axes, sweep.compare_key)];
  const bool categorical = !xa.numeric;
  std::vector<std::string> written;
  for (const std::string& metric : sweep.metrics) {
    const MetricDisplay d = DisplayOf(metric);
    PlotSpec spec;
    spec.title = d.label + " vs " + ShownKey(xa.key);
    spec.x_label = AxisLabel(xa.key);
    spec.y_label = d.label + (d.unit.empty() ? "" : " [" + d.unit + "]");
    spec.note = "mean with 95 % CI of the mean, " + std::to_string(episodes) +
                " episodes per point, common random numbers";
    if (categorical) spec.x_categories = xa.values;
    spec.empty_text = "no cell has a value: every flight failed (see sweep.md)";
    std::map<std::string, std::size_t> series_of;
    for (const CellResult& c : results) {
      std::string label;
      std::string x_value;
      for (const auto& [k, v] : c.spec.labels) {
        if (k == xa.key) {
          x_value = v;
          continue;
        }
        // the only other axis, when it has a short name, labels its series by value alone
        const bool value_alone = axes.size() == 2 && ShownKey(k) != k;
        label += (label.empty() ? "" : ", ") + (value_alone ? v : ShownKey(k) + " = " + v);
      }
      if (label.empty()) label = d.label;
      auto [it, fresh] = series_of.emplace(label, spec.series.size());
      if (fresh) {
        spec.series.push_back({});
        spec.series.back().label = label;
      }
      PlotSeries& s = spec.series[it->second];
      const auto pos = std::find(xa.values.begin(), xa.values.end(), x_value) - xa.values.begin();
      s.x.push_back(categorical ? static_cast<double>(pos) : ParseNumber(x_value));
      for (const auto& [name, summary] : c.summary.metrics) {
        if (name != metric) continue;
        s.y.push_back(summary.mean * d.scale);
        s.lo.push_back(summary.mean_ci.lo * d.scale);
        s.hi.push_back(summary.mean_ci.hi * d.scale);
      }
    }
    const std::string path = out_dir + "/" + metric + ".png";
    if (WritePlot(spec, path)) written.push_back(path);
  }
  for (const std::string& p : written) out << "wrote " << p << "\n";
}

void CheckSweep(const std::vector<SweepAxis>& axes, const SweepOptions& sweep) {
  if (axes.empty()) throw InputError("deltabench sweep: give at least one --sweep key=values");
  ValidateMetricNames(sweep.metrics, "--metrics");
  if (!sweep.compare_key.empty() &&
      std::none_of(axes.begin(), axes.end(), [&](const SweepAxis& a) { return a.key == sweep.compare_key; })) {
    throw InputError("--compare " + sweep.compare_key + ": not a swept key");
  }
}

// sweep.csv: every statistic of every metric of every cell.
std::string SweepCsv(const std::vector<SweepAxis>& axes, const std::vector<CellResult>& results) {
  std::string csv = "cell";
  for (const SweepAxis& a : axes) csv += "," + CsvQuote(a.key);
  csv += ",metric,unit,count,mean,std,min,p5,p50,p95,max,ci95_lo,ci95_hi,episodes,failures,"
         "failure_rate,failure_ci95_lo,failure_ci95_hi\n";
  for (const CellResult& r : results) {
    for (const auto& [name, s] : r.summary.metrics) {
      csv += CsvQuote(r.spec.dir_name);
      for (const auto& kv : r.spec.labels) csv += "," + CsvQuote(kv.second);
      const double rate = static_cast<double>(r.summary.failures) / static_cast<double>(r.summary.episodes);
      csv += "," + name + "," + MetricUnit(name) + "," + std::to_string(s.count) + "," + Cell(s.mean) +
             "," + Cell(s.stddev) + "," + Cell(s.min) + "," + Cell(s.p5) + "," + Cell(s.p50) + "," +
             Cell(s.p95) + "," + Cell(s.max) + "," + Cell(s.mean_ci.lo) + "," + Cell(s.mean_ci.hi) +
             "," + std::to_string(r.summary.episodes) + "," + std::to_string(r.summary.failures) +
             "," + Cell(rate) + "," + Cell(r.summary.failure_ci.lo) + "," +
             Cell(r.summary.failure_ci.hi) + "\n";
    }
  }
  return csv;
}

// The table: one row per cell, its coordinates, the metrics and the failure rate.
std::string CellTable(const std::vector<SweepAxis>& axes, const SweepOptions& sweep,
                      const std::vector<CellResult>& results) {
  std::vector<std::string> header;
  for (const SweepAxis& a : axes) header.push_back(AxisLabel(a.key));
  for (const std::string& m : sweep.metrics) {
    const MetricDisplay d = DisplayOf(m);
    header.push_back(d.label + (d.unit.empty() ? "" : " [" + d.unit + "]"));
  }
  header.push_back("failures [%]");
  std::vector<std::vector<std::string>> rows;
  for (const CellResult& r : results) {
    std::vector<std::string> row;
    for (const auto& kv : r.spec.labels) row.push_back(kv.second);
    for (const std::string& m : sweep.metrics) {
      for (const auto& [name, s] : r.summary.metrics) {
        if (name == m) row.push_back(FormatMetric(s, DisplayOf(m)));
      }
    }
    row.push_back(FormatPercentCI(static_cast<double>(r.summary.failures) /
                                      static_cast<double>(r.summary.episodes),
                                  r.summary.failure_ci));
    rows.push_back(row);
  }
  return TextTable(header, rows);
}

// One line of paired.csv.
std::string PairedCsvLine(const std::string& group, const PairedRow& p) {
  const PairedComparison& c = p.result;
  return CsvQuote(group) + "," + CsvQuote(p.baseline) + "," + CsvQuote(p.candidate) + "," +
         p.metric + "," + std::to_string(c.pairs) + "," + std::to_string(c.dropped) + "," +
         Cell(c.mean_a) + "," + Cell(c.mean_b) + "," + Cell(c.relative_improvement) + "," +
         Cell(c.relative_ci.lo) + "," + Cell(c.relative_ci.hi) + "," + Cell(c.mean_difference) +
         "," + Cell(c.difference_ci.lo) + "," + Cell(c.difference_ci.hi) + "," +
         std::to_string(c.improved) + "," + std::to_string(c.worsened) + "," +
         std::to_string(c.tied) + "," + Cell(c.wilcoxon.p_value) + "," + Cell(c.t_p_value) + "\n";
}

// The paired comparisons along the compared key: writes paired.csv and returns the text
// (empty when there is no compared key or no pair).
std::string WritePairedComparisons(const std::vector<CellResult>& results,
                                   const SweepOptions& sweep, std::uint64_t seed,
                                   const std::string& out_dir) {
  if (sweep.compare_key.empty()) return "";
  std::string paired_csv =
      "group,baseline,candidate,metric,pairs,dropped,mean_baseline,mean_candidate,"
      "relative_improvement,relative_ci95_lo,relative_ci95_hi,mean_difference,"
      "difference_ci95_lo,difference_ci95_hi,improved,worsened,tied,wilcoxon_p,t_test_p\n";
  std::vector<std::vector<std::string>> prow;
  for (const PairedRow& p : PairedComparisons(results, sweep.compare_key, sweep.metrics, seed)) {
    std::string group;
    for (const auto& [k, v] : p.group) group += (group.empty() ? "" : ", ") + k + "=" + v;
    const PairedComparison& c = p.result;
    prow.push_back(
        {group.empty() ? "-" : group, p.candidate + " vs " + p.baseline, DisplayOf(p.metric).label,
         FormatMeanCI(100.0 * c.relative_improvement,
                      {100.0 * c.relative_ci.lo, 100.0 * c.relative_ci.hi, 0.95}, 3),
         FormatP(c.wilcoxon.p_value), std::to_string(c.improved) + "/" + std::to_string(c.pairs)});
    paired_csv += PairedCsvLine(group, p);
  }
  std::string paired_text;
  if (!prow.empty()) {
    paired_text =
        "Paired comparison on the same episodes (common random numbers): relative "
        "improvement of the mean error, 1 - mean(candidate)/mean(baseline), with its "
        "95 % paired-bootstrap CI (BCa); Wilcoxon signed-rank p; episodes improved / "
        "pairs (failed episodes dropped).\n\n" +
        TextTable({"group", "comparison", "metric", "improvement [%]", "Wilcoxon p", "improved"},
                  prow);
  }
  WriteFileAtomic(out_dir + "/paired.csv", paired_csv);
  return paired_text;
}

// OUT/manifest.json: the sweep's identity (its axes and values, the overrides, the
// randomisation, the episodes and the seed), its cells and whether it is whole
nlohmann::ordered_json SweepManifest(const std::string& config_path,
                                     const std::vector<std::string>& sets,
                                     const std::vector<std::string>& randomize,
                                     const std::vector<SweepAxis>& axes,
                                     const std::vector<CellSpec>& cells, const std::string& out_dir,
                                     const BatchOptions& options, bool complete) {
  nlohmann::ordered_json manifest;
  manifest["kind"] = OutputKindKey(OutputKind::kSweep);
  manifest["command_line"] = options.command_line;
  manifest["config_file"] = config_path;
  manifest["episodes_per_cell"] = options.episodes;
  manifest["master_seed"] = options.seed;
  nlohmann::ordered_json ax = nlohmann::ordered_json::array();
  for (const SweepAxis& a : axes) ax.push_back({{"key", a.key}, {"values", a.values}});
  manifest["axes"] = ax;
  manifest["set"] = sets;
  manifest["randomize"] = randomize;
  nlohmann::ordered_json cj = nlohmann::ordered_json::array();
  for (const CellSpec& c : cells) cj.push_back(out_dir + "/cells/" + c.dir_name);
  manifest["cells"] = cj;
  manifest["complete"] = complete;
  return manifest;
}

// the axes of a sweep manifest as text: "controller=px4,ndob; payload.mass=0.1,0.2"
std::string AxesText(const nlohmann::json& axes) {
  std::string text;
  for (const auto& a : axes) {
    std::string values;
    for (const auto& v : a.at("values"))
      values += (values.empty() ? "" : ",") + v.get<std::string>();
    text += (text.empty() ? "" : "; ") + a.at("key").get<std::string>() + "=" + values;
  }
  return text;
}

// A sweep's directory holds one sweep: a manifest there of another (other axes or values,
// overrides, randomisation, episodes or seed) is refused before anything is written, instead
// of mixing the two sweeps' cells in cells/. Returns whether there is one of this sweep.
bool CheckStoredSweep(const std::string& out_dir, const nlohmann::ordered_json& mine) {
  const std::string path = out_dir + "/manifest.json";
  // another kind of directory is the lock's to refuse (LockOutputDir)
  if (!std::filesystem::exists(path) || DetectOutputKind(out_dir) != OutputKind::kSweep) return false;
  nlohmann::json stored;
  try {
    stored = nlohmann::json::parse(ReadFileText(path));
    (void)AxesText(stored.at("axes"));
  } catch (const std::exception& e) {
    throw InputError("--out " + out_dir + ": " + path + " is not a sweep manifest (" + e.what() +
                     "); choose another output directory");
  }
  const nlohmann::json me = nlohmann::json::parse(mine.dump());
  std::vector<std::string> differ;
  if (stored.at("axes") != me.at("axes")) {
    differ.push_back("axes " + AxesText(stored.at("axes")) + " there, " + AxesText(me.at("axes")) +
                     " here");
  }
  for (const auto& [key, what] :
       std::vector<std::pair<std::string, std::string>>{{"set", "--set"},
                                                        {"randomize", "--randomize"},
                                                        {"episodes_per_cell", "--episodes"},
                                                        {"master_seed", "--seed"}}) {
    if (!stored.contains(key) || stored.at(key) != me.at(key)) {
      differ.push_back(what + " " + (stored.contains(key) ? stored.at(key).dump() : "absent") +
                       " there, " + me.at(key).dump() + " here");
    }
  }
  if (differ.empty()) return true;
  std::string text;
  for (const std::string& d : differ) text += (text.empty() ? "" : "; ") + d;
  throw InputError("--out " + out_dir + " holds another sweep (" + text +
                   "); refusing to mix its cells with this one's: choose another output directory");
}

}  // namespace

int RunSweep(const std::string& config_path, const std::vector<std::string>& sets,
             const std::vector<std::string>& randomize, const std::vector<SweepAxis>& axes,
             const SweepOptions& sweep, const std::string& out_dir, const BatchOptions& options,
             std::ostream& out) {
  CheckSweep(axes, sweep);
  const std::vector<CellSpec> cells = GridCells(axes);
  std::shared_ptr<const OutputDirLock> lock;
  const auto manifest = [&](bool complete) {
    return SweepManifest(config_path, sets, randomize, axes, cells, out_dir, options, complete);
  };
  // the directory is this sweep's before any cell is written: a manifest of another sweep
  // there is refused (before the cells are read, and again once the directory is locked),
  // one of this sweep kept; else this sweep's goes first, once the cells are checked
  if (MpiLaunchRank() == 0) (void)CheckStoredSweep(out_dir, manifest(false));
  BatchOptions batch_options = options;
  batch_options.before_writing = [&]() {
    if (lock && !CheckStoredSweep(out_dir, manifest(false))) {
      WriteFileAtomic(out_dir + "/manifest.json", manifest(false).dump(2) + "\n");
    }
  };
  const std::vector<CellResult> results = RunCells(config_path, sets, randomize, cells, out_dir,
                                                   batch_options, &lock, OutputKind::kSweep);
  if (results.empty()) return kExitOk;  // an MPI rank other than 0: rank 0 writes everything
  if (const std::string lost = LostCellsText(results); !lost.empty()) {
    throw std::runtime_error(lost.substr(0, lost.size() - 1));  // exit 1, no table written
  }
  WriteFileAtomic(out_dir + "/sweep.csv", SweepCsv(axes, results));
  const std::string table = CellTable(axes, sweep, results);
  const std::string paired_text = WritePairedComparisons(results, sweep, options.seed, out_dir);

  std::ostringstream md;
  md << "# Sweep of " << config_path << "\n\n"
     << options.episodes << " episodes per cell, master seed " << options.seed
     << " (the same episodes in every cell). Metrics over the ok episodes: mean [95 % CI of the "
        "mean, Student t]; failures: rate [95 % Wilson interval].\n\n"
     << table;
  if (!paired_text.empty()) md << "\n" << paired_text;
  WriteFileAtomic(out_dir + "/sweep.md", md.str());
  WriteFileAtomic(out_dir + "/manifest.json", manifest(true).dump(2) + "\n");

  std::int64_t ran = 0;
  for (const CellResult& r : results) ran += r.ran;
  const std::int64_t total = options.episodes * static_cast<std::int64_t>(results.size());
  out << total << " episodes in " << results.size() << " cells (" << ran << " run now, "
      << total - ran << " resumed)\n";
  out << "\n" << table;
  if (!paired_text.empty()) out << "\n" << paired_text;
  WriteSweepPlots(results, axes, sweep, out_dir, options.episodes, out);
  out << "wrote " << out_dir << "/{sweep.csv, sweep.md" << (sweep.compare_key.empty() ? "" : ", paired.csv")
      << ", manifest.json, cells/}\n";
  return kExitOk;  // failed episodes are results (in the table), not a failure of the sweep
}

}  // namespace deltabench::bench
