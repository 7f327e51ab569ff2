#include "bench/studies/design_run.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bench/episode/episode.h"
#include "bench/io/errors.h"
#include "bench/montecarlo/mpi_batch.h"
#include "bench/scenario/ini.h"
#include "bench/scenario/scenario.h"
#include "bench/studies/sweep.h"
#include "common/number_text.h"

namespace deltabench::bench {
namespace {

double ParseBound(const std::string& text, const std::string& origin, const DesignKey& key) {
  try {
    return ParseNumber(text);
  } catch (const std::invalid_argument&) {
    throw InputError(origin + ": '" + text + "' is not a number (expected " + key.expected() + ")");
  }
}

void CheckValue(const DesignKey& key, double value, const std::string& origin,
                const ScenarioConfig& config) {
  try {
    key.Check(config, value);
  } catch (const std::invalid_argument& e) {
    throw InputError(origin + ": " + key.key() + " = " + FormatShort(value) + " is not accepted (" +
                     e.what() + "; expected " + key.expected() + ")");
  }
}

}  // namespace

std::pair<DesignKey, double> ParseFixedKey(const std::string& text, const std::string& option,
                                           const ScenarioConfig& config) {
  const IniEntry e = ParseOverride(text, option);
  const DesignKey key = DesignKey::Resolve(e.key, e.origin);
  const double value = ParseBound(e.value, e.origin, key);
  CheckValue(key, value, e.origin, config);
  return {key, value};
}

BoundedKey ParseBoundedKey(const std::string& text, const std::string& option,
                           const ScenarioConfig& config) {
  const IniEntry e = ParseOverride(text, option);
  BoundedKey b{DesignKey::Resolve(e.key, e.origin), 0.0, 0.0, e.origin, option};
  const std::size_t colon = e.value.find(':');
  if (colon == std::string::npos || e.value.find(':', colon + 1) != std::string::npos) {
    throw InputError(e.origin + ": expected bounds LO:HI (e.g. " + e.key + "=0:5), got '" +
                     e.value + "'");
  }
  b.lo = ParseBound(e.value.substr(0, colon), e.origin, b.key);
  b.hi = ParseBound(e.value.substr(colon + 1), e.origin, b.key);
  if (!(b.lo < b.hi)) {
    throw InputError(e.origin + ": the lower bound must be below the upper (got " +
                     FormatShort(b.lo) + ":" + FormatShort(b.hi) + ")");
  }
  CheckValue(b.key, b.lo, e.origin, config);
  CheckValue(b.key, b.hi, e.origin, config);
  return b;
}

MetricGoal ParseObjective(const std::string& text, const std::string& option) {
  MetricGoal g;
  const std::size_t colon = text.find(':');
  const std::string sense = colon == std::string::npos ? "" : text.substr(0, colon);
  if (sense != "max" && sense != "min") {
    throw InputError(option + " '" + text +
                     "': expected max:METRIC or min:METRIC (e.g. max:base_max_error)");
  }
  g.maximize = sense == "max";
  g.metric = text.substr(colon + 1);
  ValidateMetricNames({g.metric}, option);
  return g;
}

MetricGoal ParseFailIf(const std::string& text, const std::string& option) {
  MetricGoal g;
  const std::size_t op = text.find_first_of("<>");
  if (op == std::string::npos || op == 0) {
    throw InputError(
        option + " '" + text +
        "': expected METRIC>VALUE or METRIC<VALUE (e.g. base_max_error>0.3, SI units)");
  }
  g.metric = text.substr(0, op);
  g.maximize = text[op] == '>';
  ValidateMetricNames({g.metric}, option);
  try {
    g.threshold = ParseNumber(text.substr(op + 1));
  } catch (const std::invalid_argument&) {
    throw InputError(option + " '" + text + "': '" + text.substr(op + 1) +
                     "' is not a number (the threshold, in the metric's SI unit)");
  }
  return g;
}

void AddFixedColumns(const AnalysisContext& context, EpisodeDesign* design) {
  for (const auto& [key, value] : context.fixed) {
    for (const DesignKey& k : design->keys) {
      if (k.key() == key.key()) {
        throw OptionError("fixed", " " + key.key() +
                                       ": the key is also a factor; a key is either "
                                       "varied or fixed");
      }
    }
    design->keys.push_back(key);
    for (std::vector<double>& row : design->values) row.push_back(value);
  }
}

void CheckDesign(const AnalysisContext& context, const EpisodeDesign& design,
                 const std::vector<std::vector<double>>& corners) {
  design.Validate();
  for (const DesignKey& k : design.keys) {
    if (!k.disturbance() && context.scenario.randomizer.Has(k.key())) {
      throw InputError(k.key() +
                       ": the key is also randomised ([randomize] or --randomize); a key is "
                       "either a factor of the analysis or drawn");
    }
  }
  if (design.values.empty()) return;
  EpisodeDesign rows = design;
  rows.values = {design.values.front(), design.values.back()};
  for (const std::vector<double>& c : corners) {
    std::vector<double> row = c;
    // a corner gives the factors; the fixed columns follow them
    for (std::size_t k = row.size(); k < design.keys.size(); ++k)
      row.push_back(design.values[0][k]);
    rows.values.push_back(row);
  }
  rows.seeds.assign(rows.values.size(), context.scenario.config.episode.seed);
  for (std::int64_t i = 0; i < rows.size(); ++i) {
    ScenarioConfig config = context.scenario.config;
    std::string where;
    for (std::size_t k = 0; k < rows.keys.size(); ++k) {
      where += (where.empty() ? "" : ", ") + rows.keys[k].key() + " = " +
               FormatShort(rows.values[static_cast<std::size_t>(i)][k]);
    }
    try {
      (void)rows.Apply(&config, i);
      ValidateScenario(config);
      (void)CheckEpisode(config, false);
    } catch (const InputError& e) {
      throw InputError("the analysis cannot fly the point " + where + ": " + e.what());
    } catch (const std::exception& e) {
      // not bad input: a plug-in whose check crashed, exited or hung (exit 1, as the others)
      throw std::runtime_error("the analysis cannot fly the point " + where + ": " + e.what());
    }
  }
}

void RequireOneProcess() {
  if (MpiLaunchRanks() > 1) {
    throw InputError(
        "this analysis is adaptive (each round needs every result of the one "
        "before): run it with --jobs on one machine, not under mpirun");
  }
}

DesignBatch RunDesign(const AnalysisContext& context, std::shared_ptr<const EpisodeDesign> design,
                      const std::string& dir, bool allow_mpi) {
  if (!allow_mpi) RequireOneProcess();
  std::vector<BatchCell> cells(1);
  cells[0].scenario = context.scenario;
  cells[0].scenario.config.external_controller = context.options.external_controller;
  cells[0].out_dir = dir;
  cells[0].config_path = context.config_path;
  cells[0].design = std::move(design);
  BatchOptions options = context.options;
  options.episodes = cells[0].design->size();
  DesignBatch result;
  result.dir = dir;
  BatchReport report;
  if (MpiLaunchRanks() > 1) {
    const MpiBatchResult mpi = RunBatchesMpi(cells, options);
    if (!mpi.root) {
      result.root = false;
      return result;
    }
    report = mpi.report;
  } else {
    report = RunBatches(cells, options);
  }
  result.ran = report.cells.at(0).ran;
  result.lost = report.cells.at(0).lost;
  result.table = ReadEpisodeTable(dir + "/episodes.csv");
  return result;
}

std::string RoundDir(const std::string& out_dir, int round, int digits) {
  std::string name = std::to_string(round);
  if (static_cast<int>(name.size()) < digits) {
    name.insert(0, static_cast<std::size_t>(digits) - name.size(), '0');
  }
  return out_dir + "/rounds/" + name;
}

void RequireComplete(const DesignBatch& batch) {
  if (batch.lost == 0) return;
  throw std::runtime_error(batch.dir + ": " + std::to_string(batch.lost) +
                           " episode(s) were lost to the bench or the machine (statuses killed / "
                           "bench_error in its episodes.csv), so the analysis is not written: "
                           "run the same command with --resume to fly them again");
}

InputError OptionError(const std::string& field, const std::string& rest) {
  return InputError(field + rest, field, "", "");
}

InputError OptionError(const std::invalid_argument& e, const std::string& prefix) {
  std::string text = e.what();
  if (text.rfind(prefix, 0) == 0) text = text.substr(prefix.size());
  const std::string field = text.substr(0, text.find(' '));
  return OptionError(field, text.substr(field.size()));
}

std::shared_ptr<const OutputDirLock> LockAnalysisDir(const std::string& out_dir, OutputKind kind,
                                                     const BatchOptions& options) {
  auto lock = LockOutputDir(out_dir, kind,
                            options.command_line.size() > 1 ? options.command_line[1] : "analysis");
  // the kind first, before the design's or the rounds' batches and the plots
  WriteStartManifest(out_dir, kind, options.command_line);
  return lock;
}

}  // namespace deltabench::bench
