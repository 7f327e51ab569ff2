#pragma once

#include <string>
#include <vector>

#include "bench/stats/sobol.h"

namespace deltabench::bench {

/// A markdown table of the analysis, one row per factor: name, its distribution (when
/// `distributions` is given), "S_i [CI]", "S_Ti [CI]", padded by TextTable
/// (bench/studies/sweep.h) as the sweep tables are. Indices print
/// with 3 decimals ("0.314 [0.301, 0.327]"): they are shares of a variance, so absolute
/// precision is what reads; undefined values print "nan". Throws std::invalid_argument if
/// `names` (or a non-empty `distributions`) does not have one entry per factor.
std::string SobolTable(const SobolAnalysis& analysis, const std::vector<std::string>& names,
                       const std::vector<std::string>& distributions = {});

}  // namespace deltabench::bench
