#include "bench/studies/sobol_table.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "bench/studies/sweep.h"
#include "common/number_text.h"

namespace deltabench::bench {
namespace {

// an index with 3 decimals; "nan" when undefined, never "-0.000"
std::string FormatIndex(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  if (s == "-0.000") s = "0.000";
  return s;
}

std::string FormatIndexCI(double v, double lo, double hi) {
  return FormatIndex(v) + " [" + FormatIndex(lo) + ", " + FormatIndex(hi) + "]";
}

}  // namespace

std::string SobolTable(const SobolAnalysis& analysis, const std::vector<std::string>& names,
                       const std::vector<std::string>& distributions) {
  if (names.size() != analysis.factors.size()) {
    throw std::invalid_argument("Sobol table: " + std::to_string(names.size()) + " names for " +
                                std::to_string(analysis.factors.size()) + " factors");
  }
  if (!distributions.empty() && distributions.size() != names.size()) {
    throw std::invalid_argument("Sobol table: " + std::to_string(distributions.size()) +
                                " distributions for " + std::to_string(names.size()) + " factors");
  }
  const std::string ci = FormatShort(100.0 * analysis.level) + " % CI";
  std::vector<std::string> header = {"factor", "S_i [" + ci + "]", "S_Ti [" + ci + "]"};
  if (!distributions.empty()) header.insert(header.begin() + 1, "distribution");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t j = 0; j < names.size(); ++j) {
    const SobolIndex& f = analysis.factors[j];
    rows.push_back({names[j], FormatIndexCI(f.first, f.first_lo, f.first_hi),
                    FormatIndexCI(f.total, f.total_lo, f.total_hi)});
    if (!distributions.empty()) rows.back().insert(rows.back().begin() + 1, distributions[j]);
  }
  return TextTable(header, rows);
}

}  // namespace deltabench::bench
