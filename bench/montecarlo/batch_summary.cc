#include "bench/montecarlo/batch_summary.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench/episode/metrics.h"
#include "bench/io/atomic_file.h"
#include "bench/scenario/params.h"

namespace deltabench::bench {
namespace {

nlohmann::ordered_json SummaryToJson(const Summary& s) {
  nlohmann::ordered_json j;
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  j["count"] = s.count;
  j["mean"] = num(s.mean);
  j["std"] = num(s.stddev);
  j["min"] = num(s.min);
  j["p5"] = num(s.p5);
  j["p50"] = num(s.p50);
  j["p95"] = num(s.p95);
  j["max"] = num(s.max);
  j["ci95"] = {num(s.mean_ci.lo), num(s.mean_ci.hi)};
  j["ci_method"] = "student_t";
  return j;
}

}  // namespace

BatchSummary SummarizeTable(const EpisodeTable& table) {
  BatchSummary s;
  s.episodes = static_cast<std::int64_t>(table.index.size());
  s.failures = table.failures();
  s.failure_ci = WilsonInterval(s.failures, s.episodes, 0.95);
  std::map<std::string, std::int64_t> counts;
  for (const std::string& st : table.status) ++counts[st];
  s.status_counts.assign(counts.begin(), counts.end());
  for (const std::string& m : table.metric_names) s.metrics.emplace_back(m, Summarize(table.OkValues(m)));
  for (std::size_t d = 0; d < table.drawn_keys.size(); ++d) {
    std::vector<double> values;
    bool numeric = true;
    for (const std::string& v : table.drawn[d]) {
      if (v.empty()) continue;
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end != v.c_str() + v.size()) {
        numeric = false;
        break;
      }
      values.push_back(x);
    }
    if (numeric) s.drawn.emplace_back(table.drawn_keys[d], Summarize(values));
  }
  return s;
}

std::string SummaryJson(const BatchSummary& summary, std::uint64_t master_seed) {
  nlohmann::ordered_json j;
  j["episodes"] = summary.episodes;
  j["master_seed"] = master_seed;
  nlohmann::ordered_json counts = nlohmann::ordered_json::object();
  for (const auto& [k, v] : summary.status_counts) counts[k] = v;
  j["status_counts"] = counts;
  j["failures"] = summary.failures;
  j["failure_rate"] = summary.episodes > 0 ? static_cast<double>(summary.failures) /
                                                 static_cast<double>(summary.episodes)
                                           : 0.0;
  j["failure_rate_ci95"] = {summary.failure_ci.lo, summary.failure_ci.hi};
  j["failure_ci_method"] = "wilson";
  j["metrics_over"] = "episodes with status ok";
  nlohmann::ordered_json metrics;
  for (const auto& [name, s] : summary.metrics) {
    nlohmann::ordered_json m;
    m["unit"] = MetricUnit(name);
    m.update(SummaryToJson(s));
    metrics[name] = m;
  }
  j["metrics"] = metrics;
  nlohmann::ordered_json drawn = nlohmann::ordered_json::object();
  for (const auto& [name, s] : summary.drawn) drawn[name] = SummaryToJson(s);
  j["drawn"] = drawn;
  return j.dump(2) + "\n";
}

void WriteBatchSummary(const std::string& dir, const BatchSummary& summary,
                       std::uint64_t master_seed, const std::string& name,
                       const std::string& controller,
                       const std::vector<std::pair<std::string, std::string>>& labels) {
  WriteFileAtomic(dir + "/summary.json", SummaryJson(summary, master_seed));
  std::string title = name + ", controller " + controller;
  for (const auto& [k, v] : labels) title += ", " + k + " = " + v;
  WriteFileAtomic(dir + "/summary.md", SummaryMarkdown(summary, title));
}

std::string SummaryMarkdown(const BatchSummary& summary, const std::string& title) {
  std::ostringstream md;
  md << "# " << title << "\n\n";
  const double rate = summary.episodes > 0 ? static_cast<double>(summary.failures) /
                                                 static_cast<double>(summary.episodes)
                                           : 0.0;
  md << summary.episodes << " episodes, " << summary.failures << " failed: failure rate "
     << FormatMeanCI(100.0 * rate,
                     {100.0 * summary.failure_ci.lo, 100.0 * summary.failure_ci.hi, 0.95}, 3)
     << " % (95 % Wilson interval). Statuses:";
  for (const auto& [k, v] : summary.status_counts) md << " " << k << " " << v << ";";
  md << "\n\nMetrics over the ok episodes: mean [95 % confidence interval of the mean, Student t], "
        "standard deviation and percentiles.\n\n";
  md << "| metric | unit | mean [95 % CI] | std | min | p5 | p50 | p95 | max |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&md](const std::string& name, const std::string& unit_in, const Summary& s) {
    std::string unit = unit_in;
    double scale = 1.0;
    if (unit == "m") {
      unit = "mm";
      scale = 1e3;
    } else if (unit == "rad") {
      unit = "deg";
      scale = 180.0 / M_PI;
    }
    const auto f = [scale](double v) { return FormatSignificant(v * scale, 4); };
    md << "| " << name << " | " << unit << " | "
       << FormatMeanCI(s.mean * scale, {s.mean_ci.lo * scale, s.mean_ci.hi * scale, 0.95}, 4)
       << " | " << f(s.stddev) << " | " << f(s.min) << " | " << f(s.p5) << " | " << f(s.p50)
       << " | " << f(s.p95) << " | " << f(s.max) << " |\n";
  };
  for (const auto& [name, s] : summary.metrics) row(name, MetricUnit(name), s);
  if (!summary.drawn.empty()) {
    md << "\nDrawn parameters (all episodes):\n\n"
          "| parameter | unit | mean [95 % CI] | std | min | p5 | p50 | p95 | max |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [name, s] : summary.drawn) {
      const Param* p = ParamTable::Scenario().Find(name);
      row(name, p != nullptr ? p->unit : std::string(), s);
    }
  }
  return md.str();
}

}  // namespace deltabench::bench
