#pragma once

#include <string>
#include <vector>

/// Line plots with confidence-interval bars, drawn by gnuplot (pngcairo terminal) from a
/// script written next to the PNG (so a plot can be restyled and redrawn by hand).
namespace deltabench::bench {

/// One line of a plot: points (x, y) with an interval [lo, hi] drawn as an error bar.
struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> lo;
  std::vector<double> hi;
};

struct PlotSpec {
  std::string title;
  std::string x_label;  ///< with its unit, e.g. "payload mass [kg]"
  std::string y_label;  ///< with its unit
  /// Categorical x axis: the tick labels of x = 0, 1, 2, ... (empty: numeric axis).
  std::vector<std::string> x_categories;
  std::vector<PlotSeries> series;
  std::string note;  ///< small text under the title (e.g. "mean, 95 % CI, N = 20")
};

/// True when a gnuplot executable is on PATH.
bool GnuplotAvailable();

/// Writes `png_path` (1200 x 800 px) and its script `png_path` with ".gp" in place of
/// ".png". Returns false, writing nothing, when gnuplot is not installed. Throws
/// std::runtime_error when gnuplot fails on the script.
bool WritePlot(const PlotSpec& spec, const std::string& png_path);

}  // namespace deltabench::bench
