#include "bench/studies/sensitivity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "bench/io/atomic_file.h"
#include "bench/io/csv.h"
#include "bench/io/errors.h"
#include "bench/io/plot.h"
#include "bench/montecarlo/mpi_batch.h"
#include "bench/scenario/ini.h"
#include "bench/scenario/manifest.h"
#include "bench/scenario/plugin_library.h"
#include "bench/stats/sobol.h"
#include "bench/studies/sobol_table.h"
#include "bench/studies/sweep.h"
#include "common/number_text.h"

namespace deltabench::bench {
namespace {

constexpr const char* kNoiseName = "noise";

// a unit coordinate kept inside (0, 1), so that an unbounded distribution's inverse CDF
// stays finite (the Sobol points after the origin never reach 0 or 1; a guard all the same)
double Inside(double u) { return std::min(std::max(u, 0x1p-53), 1.0 - 0x1p-53); }

std::vector<std::string> FactorNames(const SensitivityOptions& o) {
  std::vector<std::string> names;
  for (const SensitivityFactor& f : o.factors) names.push_back(f.key.key());
  if (o.noise_factor) names.emplace_back(kNoiseName);
  return names;
}

}  // namespace

SensitivityFactor ParseSensitivityFactor(const std::string& text, const std::string& option,
                                         const ScenarioConfig& config) {
  const IniEntry e = ParseOverride(text, option);
  SensitivityFactor f{DesignKey::Resolve(e.key, e.origin), {}, e.origin};
  try {
    f.dist = ParseDistribution(e.value);
  } catch (const std::invalid_argument& ex) {
    throw InputError(e.origin + ": " + ex.what());
  }
  if (f.dist.kind == Distribution::Kind::kChoice) {
    throw InputError(e.origin +
                     ": a factor needs a numeric distribution (uniform, normal or "
                     "lognormal), not choice(...)");
  }
  for (double v : {f.dist.CheckedLow(), f.dist.CheckedHigh()}) {
    try {
      f.key.Check(config, v);
    } catch (const std::invalid_argument& ex) {
      throw InputError(e.origin + ": the distribution reaches " + FormatShort(v) + ", which " +
                       f.key.key() + " does not accept (" + ex.what() + "; expected " +
                       f.key.expected() + "); narrow it with min= / max=");
    }
  }
  return f;
}

std::int64_t SensitivityEpisodes(const SensitivityOptions& o) {
  const std::int64_t d = static_cast<std::int64_t>(o.factors.size()) + (o.noise_factor ? 1 : 0);
  return o.samples * (d + 2);
}

EpisodeDesign SensitivityDesign(const AnalysisContext& context, const SensitivityOptions& o) {
  const int d = static_cast<int>(o.factors.size());
  const int dd = d + (o.noise_factor ? 1 : 0);
  std::vector<std::vector<double>> a, b;
  SobolMatrices(o.samples, d, &a, &b);
  EpisodeDesign design;
  design.kind = std::string("sensitivity: Saltelli design, ") + std::to_string(o.samples) +
                " samples, noise " + (o.noise_factor ? "a factor" : "fixed");
  for (const SensitivityFactor& f : o.factors) design.keys.push_back(f.key);
  const auto values = [&](const std::vector<double>& u) {
    std::vector<double> v(static_cast<std::size_t>(d));
    for (int j = 0; j < d; ++j) v[j] = o.factors[j].dist.Sample(Inside(u[j]));
    return v;
  };
  const std::uint64_t master = context.options.seed;
  const std::uint64_t fixed_seed = EpisodeSeed(master, 0);
  for (std::int64_t i = 0; i < o.samples; ++i) {
    const std::vector<double> va = values(a[i]);
    const std::vector<double> vb = values(b[i]);
    const std::uint64_t sa = o.noise_factor ? EpisodeSeed(master, 2 * i) : fixed_seed;
    const std::uint64_t sb = o.noise_factor ? EpisodeSeed(master, 2 * i + 1) : fixed_seed;
    design.values.push_back(va);
    design.seeds.push_back(sa);
    design.values.push_back(vb);
    design.seeds.push_back(sb);
    for (int j = 0; j < dd; ++j) {
      std::vector<double> row = va;
      if (j < d) row[j] = vb[j];
      design.values.push_back(row);
      design.seeds.push_back(j < d ? sa : sb);  // j == d: the noise, B's seed
    }
  }
  AddFixedColumns(context, &design);
  return design;
}

namespace {

// Checks the options (InputError by option field, nothing written).
void CheckSensitivityOptions(const SensitivityOptions& o) {
  if (o.factors.empty()) throw OptionError("factors", ": give at least one (KEY=DIST)");
  if (o.samples < 2 || o.samples > 1000000) {
    throw OptionError("samples", " " + std::to_string(o.samples) +
                                     ": expected an integer in [2, 1000000] (the Saltelli base "
                                     "samples)");
  }
  if (o.resamples < 100 || o.resamples > 100000) {
    throw OptionError("resamples",
                      " " + std::to_string(o.resamples) + ": expected an integer in [100, 100000]");
  }
  for (std::size_t i = 0; i < o.factors.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (o.factors[i].key.key() == o.factors[j].key.key()) {
        throw InputError(o.factors[i].origin + ": " + o.factors[i].key.key() +
                         " is given twice as a factor");
      }
    }
  }
  if (o.metrics.empty()) throw OptionError("metrics", ": give at least one metric");
  try {
    ValidateMetricNames(o.metrics, "metrics");
  } catch (const InputError& e) {
    throw OptionError("metrics", std::string(e.what()).substr(std::string("metrics").size()));
  }
}

// The design, checked against the scenario at the extremes each factor takes in it (all low
// and all high).
std::shared_ptr<const EpisodeDesign> CheckedDesign(const AnalysisContext& context,
                                                   const SensitivityOptions& o) {
  auto design = std::make_shared<EpisodeDesign>(SensitivityDesign(context, o));
  std::vector<std::vector<double>> corners(2, std::vector<double>(o.factors.size()));
  for (std::size_t j = 0; j < o.factors.size(); ++j) {
    corners[0][j] = corners[1][j] = design->values[0][j];
    for (const std::vector<double>& row : design->values) {
      corners[0][j] = std::min(corners[0][j], row[j]);
      corners[1][j] = std::max(corners[1][j], row[j]);
    }
  }
  CheckDesign(context, *design, corners);
  return design;
}

// the outputs of the analysis as they are assembled, metric by metric
struct SensitivityReport {
  std::string csv;
  std::string md;
  nlohmann::ordered_json per_metric = nlohmann::ordered_json::object();
};

// The head of sensitivity.md: the design and the estimators.
std::string SensitivityMdHead(const SensitivityOptions& o, std::int64_t episodes, int dd) {
  std::string md = "# Sensitivity indices\n\n";
  md += "Saltelli design, N = " + std::to_string(o.samples) + " base samples, " +
        std::to_string(episodes) + " episodes (N x (" + std::to_string(dd) +
        " factors + 2)); first-order S_i (Saltelli 2010) and total-effect S_Ti (Jansen) with " +
        FormatShort(o.level * 100) + " % percentile bootstrap intervals (" +
        std::to_string(o.resamples) + " resamples). Noise (wind, turbulence and sensor " +
        "realisation, the episode seed): " +
        (o.noise_factor ? "a factor" : "fixed (one seed for every episode)") + ".\n";
  return md;
}

// One metric's indices: its rows of sensitivity.csv, its bar chart, its table in the report
// and on `out`, and its entry of the manifest.
void AnalyseMetric(const AnalysisContext& context, const SensitivityOptions& o,
                   const DesignBatch& batch, std::int64_t episodes,
                   const std::vector<std::string>& names, const std::vector<std::string>& dists,
                   const std::string& metric, const std::string& out_dir, std::ostream& out,
                   SensitivityReport* report) {
  const int dd = static_cast<int>(names.size());
  const std::vector<double> y = batch.table.OkValues(metric);
  const SobolAnalysis r =
      EstimateSobol(y, o.samples, dd, o.resamples, context.options.seed, o.level);
  const MetricDisplay disp = DisplayOf(metric);
  BarChartSpec chart;
  chart.title = "Sensitivity of " + disp.label + ": " +
                ControllerDisplayName(context.scenario.config) + ", " +
                context.scenario.config.episode.name;
  chart.y_label = "Sobol index";
  chart.note = "N = " + std::to_string(o.samples) + " (" + std::to_string(r.used) + " used), " +
               std::to_string(episodes) + " episodes, " + FormatShort(o.level * 100) +
               " % bootstrap CI";
  BarSeries first{"first order S_i", {}, {}, {}};
  BarSeries total{"total effect S_Ti", {}, {}, {}};
  for (int j = 0; j < dd; ++j) {
    const SobolIndex& s = r.factors[static_cast<std::size_t>(j)];
    const std::string& dist = dists[static_cast<std::size_t>(j)];
    report->csv += CsvQuote(metric) + "," + CsvQuote(names[j]) + "," + CsvQuote(dist) + "," +
                   FormatDouble(s.first) + "," + FormatDouble(s.first_lo) + "," +
                   FormatDouble(s.first_hi) + "," + FormatDouble(s.total) + "," +
                   FormatDouble(s.total_lo) + "," + FormatDouble(s.total_hi) + "," +
                   std::to_string(o.samples) + "," + std::to_string(r.used) + "," +
                   FormatDouble(r.mean) + "," + FormatDouble(r.variance) + "\n";
    chart.categories.push_back(names[j]);
    first.value.push_back(s.first);
    first.lo.push_back(s.first_lo);
    first.hi.push_back(s.first_hi);
    total.value.push_back(s.total);
    total.lo.push_back(s.total_lo);
    total.hi.push_back(s.total_hi);
  }
  chart.series = {first, total};
  const std::string table = SobolTable(r, names, dists);
  char head[256];
  std::snprintf(head, sizeof head, "mean %.4g %s, std %.4g %s; %lld of %lld samples used",
                r.mean * disp.scale, disp.unit.c_str(), std::sqrt(r.variance) * disp.scale,
                disp.unit.c_str(), static_cast<long long>(r.used),
                static_cast<long long>(o.samples));
  // a metric that barely moves: its indices share out a variance that does not matter
  std::string flat;
  if (std::isfinite(r.variance) && std::sqrt(r.variance) < 1e-4 * std::abs(r.mean)) {
    flat = "the metric barely varies (std / mean = " +
           FormatShort(std::sqrt(r.variance) / std::abs(r.mean)) +
           "): the factors do not move it, and its indices share out round-off and "
           "negligible effects\n";
  }
  report->md += "\n## " + disp.label + " (" + metric + ")\n\n" + head + "\n\n" + flat + table;
  out << disp.label << " (" << metric << "): " << head << "\n" << flat << table << "\n";
  WriteBarChart(chart, out_dir + "/sensitivity_" + metric + ".png");
  nlohmann::ordered_json m;
  m["used"] = r.used;
  m["mean"] = r.mean;
  m["variance"] = r.variance;
  report->per_metric[metric] = m;
}

// OUT/manifest.json: the scenario's manifest and the analysis's settings
nlohmann::ordered_json SensitivityManifest(const AnalysisContext& context,
                                           const SensitivityOptions& o, std::int64_t episodes,
                                           const nlohmann::ordered_json& per_metric) {
  nlohmann::ordered_json j =
      Manifest(context.scenario.config, context.config_path, context.options.command_line,
               "sensitivity");
  nlohmann::ordered_json s;
  nlohmann::ordered_json f = nlohmann::ordered_json::object();
  for (const SensitivityFactor& x : o.factors) f[x.key.key()] = x.dist.Text();
  s["factors"] = f;
  s["noise"] = o.noise_factor ? "factor" : "fixed";
  s["samples"] = o.samples;
  s["episodes"] = episodes;
  s["master_seed"] = context.options.seed;
  s["bootstrap"] = o.resamples;
  s["level"] = o.level;
  s["metrics"] = per_metric;
  s["design"] = "design/";
  j["sensitivity"] = s;
  j["complete"] = true;  // written last: the analysis is whole
  return j;
}

}  // namespace

int RunSensitivity(const AnalysisContext& context, const SensitivityOptions& o,
                   const std::string& out_dir, std::ostream& out) {
  CheckSensitivityOptions(o);
  const std::shared_ptr<const EpisodeDesign> design = CheckedDesign(context, o);
  const std::int64_t episodes = design->size();

  std::shared_ptr<const OutputDirLock> lock;
  if (MpiLaunchRank() == 0)
    lock = LockAnalysisDir(out_dir, OutputKind::kSensitivity, context.options);
  const DesignBatch batch = RunDesign(context, design, out_dir + "/design", true);
  if (!batch.root) return kExitOk;
  RequireComplete(batch);
  if (context.options.shard_count >= 1) {
    out << "shard " << context.options.shard_index + 1 << "/" << context.options.shard_count << ": "
        << batch.table.index.size() << " of " << episodes << " design episodes in " << batch.dir
        << "\nmerge the shards' design directories into OUT/design (deltabench merge "
           "S1/design ... --out OUT/design), then run this command again with --out OUT "
           "--resume for the indices\n";
    return kExitOk;
  }

  const std::vector<std::string> names = FactorNames(o);
  SensitivityReport report;
  report.csv =
      "metric,factor,distribution,first,first_lo,first_hi,total,total_lo,total_hi,samples,used,"
      "mean,variance\n";
  report.md = SensitivityMdHead(o, episodes, static_cast<int>(names.size()));
  std::vector<std::string> dists;  // the table's and the CSV's distribution column
  for (const SensitivityFactor& f : o.factors) dists.push_back(f.dist.Text());
  if (o.noise_factor) dists.emplace_back("episode seed");
  for (const std::string& metric : o.metrics) {
    AnalyseMetric(context, o, batch, episodes, names, dists, metric, out_dir, out, &report);
  }
  if (batch.table.failures() > 0) {
    const std::string note = std::to_string(batch.table.failures()) + " of " +
                             std::to_string(episodes) +
                             " episodes failed; their samples are left out of the indices";
    report.md += "\n" + note + ".\n";
    out << note << "\n";
  }
  WriteFileAtomic(out_dir + "/sensitivity.csv", report.csv);
  WriteFileAtomic(out_dir + "/sensitivity.md", report.md);
  WriteFileAtomic(out_dir + "/manifest.json",
                  SensitivityManifest(context, o, episodes, report.per_metric).dump(2) + "\n");
  return kExitOk;
}

}  // namespace deltabench::bench
