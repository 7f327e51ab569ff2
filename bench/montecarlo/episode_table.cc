#include "bench/montecarlo/episode_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "bench/episode/metrics.h"
#include "bench/io/atomic_file.h"
#include "bench/io/csv.h"
#include "common/number_text.h"

namespace deltabench::bench {
namespace {

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

// A metric cell as FormatRow writes it: empty (no value: NaN) or the whole cell one number
// in std::to_chars's form ("inf" and "-inf" included); throws std::runtime_error naming the
// file, line and column otherwise (std::stod would throw std::invalid_argument or
// std::out_of_range for junk or "1e999", and read "1.5abc" as 1.5).
double MetricCell(const std::string& cell, const std::string& where, const std::string& column) {
  if (cell.empty()) return std::numeric_limits<double>::quiet_NaN();
  double value = 0.0;
  const char* last = cell.data() + cell.size();
  const auto [end, ec] = std::from_chars(cell.data(), last, value);
  if (ec != std::errc() || end != last) {
    throw std::runtime_error(where + ": " + column + " '" + cell + "' is not a number");
  }
  return value;
}

}  // namespace

bool IsBenchStatus(const std::string& status) {
  return status == kStatusKilled || status == kStatusBenchError;
}

std::vector<std::string> MetricNames() {
  std::vector<std::string> names;
  for (const auto& [name, value] : MetricList(EpisodeMetrics{})) names.push_back(name);
  return names;
}

std::string FormatRow(std::int64_t index, std::uint64_t seed, const std::vector<std::string>& drawn,
                      std::size_t drawn_count, const std::vector<double>* metrics,
                      const std::string& status, const std::string& reason) {
  std::string row = std::to_string(index) + "," + std::to_string(seed);
  for (std::size_t k = 0; k < drawn_count; ++k) {
    row += "," + (k < drawn.size() ? CsvQuote(drawn[k]) : std::string());
  }
  const std::size_t n_metrics = MetricNames().size();
  for (std::size_t k = 0; k < n_metrics; ++k) {
    row += ",";
    // a metric without a value (NaN: no tick after the settle time) is an empty cell
    if (metrics != nullptr && !std::isnan((*metrics)[k])) row += FormatDouble((*metrics)[k]);
  }
  row += "," + CsvQuote(status) + "," + CsvQuote(OneLine(reason));
  return row;
}

std::vector<double> EpisodeTable::OkValues(const std::string& metric) const {
  const auto it = std::find(metric_names.begin(), metric_names.end(), metric);
  if (it == metric_names.end()) throw std::invalid_argument("no metric '" + metric + "'");
  const std::vector<double>& column = metrics[static_cast<std::size_t>(it - metric_names.begin())];
  std::vector<double> out(column.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t r = 0; r < column.size(); ++r) {
    if (status[r] == "ok") out[r] = column[r];
  }
  return out;
}

std::int64_t EpisodeTable::failures() const {
  return static_cast<std::int64_t>(
      std::count_if(status.begin(), status.end(), [](const std::string& s) { return s != "ok"; }));
}

EpisodeTable ReadEpisodeTable(const std::string& path) {
  const std::vector<std::string> lines = CompleteLines(ReadFileText(path));
  if (lines.empty()) throw std::runtime_error(path + ": empty");
  const std::vector<std::string> header = CsvSplit(lines[0]);
  if (header.size() < 4 || header[0] != "index" || header[1] != "seed" ||
      header[header.size() - 2] != "status" || header.back() != "reason") {
    throw std::runtime_error(path + ": not an episodes.csv header");
  }
  EpisodeTable t;
  const std::vector<std::string> metric_names = MetricNames();
  std::vector<std::size_t> metric_cols;
  std::vector<std::size_t> drawn_cols;
  for (std::size_t c = 2; c + 2 < header.size(); ++c) {
    if (std::find(metric_names.begin(), metric_names.end(), header[c]) != metric_names.end()) {
      t.metric_names.push_back(header[c]);
      metric_cols.push_back(c);
    } else {
      t.drawn_keys.push_back(header[c]);
      drawn_cols.push_back(c);
    }
  }
  t.metrics.resize(metric_cols.size());
  t.drawn.resize(drawn_cols.size());
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> cells = CsvSplit(lines[k]);
    if (cells.size() != header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(k + 1) + ": wrong number of cells");
    }
    std::int64_t index = 0;
    std::uint64_t seed = 0;
    if (!ParseInt64(cells[0], &index) || !ParseUint64(cells[1], &seed)) {
      throw std::runtime_error(path + ":" + std::to_string(k + 1) + ": bad index or seed");
    }
    t.index.push_back(index);
    t.seed.push_back(seed);
    t.status.push_back(cells[header.size() - 2]);
    t.reason.push_back(cells.back());
    for (std::size_t m = 0; m < metric_cols.size(); ++m) {
      const std::string& v = cells[metric_cols[m]];
      t.metrics[m].push_back(
          MetricCell(v, path + ":" + std::to_string(k + 1), header[metric_cols[m]]));
    }
    for (std::size_t d = 0; d < drawn_cols.size(); ++d) t.drawn[d].push_back(cells[drawn_cols[d]]);
  }
  return t;
}

}  // namespace deltabench::bench
