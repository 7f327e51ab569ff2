#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "bench/io/plot.h"
#include "bench/montecarlo/batch.h"
#include "bench/stats/stats.h"

/// Sweeps: a Cartesian grid of cells over any keys, each cell a Monte Carlo batch with the
/// same master seed (common random numbers: episode i of every cell meets the same wind,
/// draws and noise), summarised per cell, compared pair by pair and plotted.
namespace deltabench::bench {

/// One swept key and its values (text, each accepted by the key).
struct SweepAxis {
  std::string key;  ///< canonical ("controller.name" for "controller")
  std::vector<std::string> values;
  bool numeric{false};  ///< every value is a number (plotted on a numeric axis)
};

/// Parses "key=v1,v2,..." or, for a numeric key, the inclusive range "key=a:step:b"
/// (e.g. payload.mass=0:0.1:0.4 gives 0, 0.1, 0.2, 0.3, 0.4). Throws InputError for an
/// unknown key, an empty list or value, a range that is empty or too long (> 10000
/// values), or a value the key does not accept.
SweepAxis ParseSweepAxis(const std::string& text);

/// One cell of a grid: its coordinates and the overrides that make it.
struct CellSpec {
  std::vector<std::pair<std::string, std::string>> labels;  ///< key -> value, axis order
  std::vector<std::string> sets;                            ///< "key=value"
  std::string dir_name;                                     ///< "003_payload.mass=0.3"
};

/// The cells of the grid, first axis slowest. Throws InputError when two axes have the
/// same key.
std::vector<CellSpec> GridCells(const std::vector<SweepAxis>& axes);

/// How a metric is shown in tables and plots.
struct MetricDisplay {
  std::string label;  ///< "base position RMSE"
  std::string unit;   ///< "mm"
  double scale{1.0};  ///< SI value x scale = shown value
};
MetricDisplay DisplayOf(const std::string& metric);

/// A fraction and its interval as percent, "12.3 [10.1, 14.5]".
std::string FormatPercentCI(double v, const Interval& ci);
/// A p-value to two significant digits, "<1e-4" below 1e-4, "nan" when undefined.
std::string FormatP(double p);

/// A finished cell: what it is and its per-episode table.
struct CellResult {
  CellSpec spec;
  std::string dir;
  EpisodeTable table;
  BatchSummary summary;
  std::int64_t ran{0};  ///< episodes run by this invocation (the rest were resumed)
  std::int64_t lost{0};  ///< rows lost to the bench or the machine (CellReport::lost)
};

/// "DIR: K of N episodes were lost to the bench or the machine ...: run the same command
/// with --resume ..." for each cell with lost rows, one line each ("" when none).
std::string LostCellsText(const std::vector<CellResult>& cells);

/// Builds the cells (LoadBatchScenario of `config_path` with `sets` + the cell's own
/// overrides and `randomize`), runs them all on one worker pool into OUT/cells/<dir_name>
/// and reads back their tables. Under an MPI launch with more than one rank the episodes of
/// every cell are spread over the ranks in one pass (RunBatchesMpi) and only rank 0 reads
/// the tables back: the other ranks get an empty result. With `lock` (and on rank 0), once
/// the cells are checked, locks `out_dir` as a directory of `kind` (bench/io/output_dir.h)
/// and hands the lock over. Throws InputError when a cell overrides a randomised key, and
/// whatever RunBatches throws.
std::vector<CellResult> RunCells(const std::string& config_path,
                                 const std::vector<std::string>& sets,
                                 const std::vector<std::string>& randomize,
                                 const std::vector<CellSpec>& cells, const std::string& out_dir,
                                 const BatchOptions& options,
                                 std::shared_ptr<const OutputDirLock>* lock = nullptr,
                                 OutputKind kind = OutputKind::kNone);

/// Paired comparison of a candidate against a baseline cell on the same episodes.
struct PairedRow {
  std::vector<std::pair<std::string, std::string>> group;  ///< the other axes' values
  std::string baseline;
  std::string candidate;
  std::string metric;
  PairedComparison result;
};

/// For every group of cells that differ only in `compare_key`, compares each value of it
/// against the first (the baseline) on each metric (episodes that failed in either cell
/// are dropped). Bootstrap seeded with `seed`.
std::vector<PairedRow> PairedComparisons(const std::vector<CellResult>& cells,
                                         const std::string& compare_key,
                                         const std::vector<std::string>& metrics,
                                         std::uint64_t seed);

struct SweepOptions {
  std::vector<std::string> metrics;  ///< shown in the table and plotted
  std::string compare_key;           ///< paired comparisons along this axis ("" = none)
};

/// Runs a sweep and writes OUT/sweep.csv (one row per cell x metric with every statistic),
/// OUT/sweep.md (the table and the paired comparisons), OUT/paired.csv, OUT/<metric>.png
/// and OUT/manifest.json; prints the table to `out`. Returns the exit code: 0 once every
/// cell is complete (failed episodes are results, counted in the failure rates). Throws
/// std::runtime_error (exit 1) naming the cells, and writes no table, when episodes were
/// lost to the bench or the machine (--resume runs them again).
int RunSweep(const std::string& config_path, const std::vector<std::string>& sets,
             const std::vector<std::string>& randomize, const std::vector<SweepAxis>& axes,
             const SweepOptions& sweep, const std::string& out_dir, const BatchOptions& options,
             std::ostream& out);

/// "12.3 [11.8, 12.9]" of a metric summary in display units.
std::string FormatMetric(const Summary& s, const MetricDisplay& d);

/// A markdown table whose columns are padded to equal width, so that it reads as well in
/// a terminal as rendered.
std::string TextTable(const std::vector<std::string>& header,
                      const std::vector<std::vector<std::string>>& rows);

/// Checks that every name in `metrics` is a metric of MetricList; throws InputError.
void ValidateMetricNames(const std::vector<std::string>& metrics, const std::string& option);

}  // namespace deltabench::bench
