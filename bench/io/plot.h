#pragma once

#include <limits>
#include <functional>
#include <string>
#include <vector>

/// Line plots and grouped bar charts with confidence-interval bars, drawn by gnuplot
/// (pngcairo terminal) from a script written next to the PNG (so a plot can be restyled
/// and redrawn by hand).
namespace deltabench::bench {

/// One line of a plot: points (x, y) with an interval [lo, hi] drawn as an error bar.
struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> lo;
  std::vector<double> hi;
  /// How it is drawn: points joined by a line with their error bars (the default), points
  /// alone (lo and hi unused) or a step line (lo and hi unused).
  enum class Style { kErrorLines, kPoints, kSteps };
  Style style{Style::kErrorLines};
};

struct PlotSpec {
  std::string title;
  std::string x_label;  ///< with its unit, e.g. "payload mass [kg]"
  std::string y_label;  ///< with its unit
  /// Categorical x axis: the tick labels of x = 0, 1, 2, ... (empty: numeric axis).
  std::vector<std::string> x_categories;
  std::vector<PlotSeries> series;
  std::string note;  ///< small text under the title (e.g. "mean, 95 % CI, N = 20")
  /// The key inside the plot's top left corner (else outside, to the right).
  bool key_inside{false};
  /// What the plot says, in its middle, when no point has a value (every y undefined: a
  /// sweep whose flights all failed); the axes are drawn as usual, the y axis over [0, 1].
  std::string empty_text{"no point has a value"};
};

/// Building blocks of a gnuplot script, for plots of another kind (the failure envelope's
/// map, bench/studies/envelope_plot.cc).
/// Text shown literally by gnuplot's enhanced-text mode (its markup characters escaped).
std::string GnuplotLiteral(const std::string& s);
/// A gnuplot string literal in single quotes.
std::string GnuplotQuote(const std::string& s);
/// A number as gnuplot reads it back ("NaN" when not finite).
std::string GnuplotNumber(double v);
/// The script of `png_path`: ".gp" in place of ".png".
std::string GnuplotScriptPath(const std::string& png_path);
/// The head of a script: terminal (1200 x `height` px), output, title with its note (small,
/// under it), y label.
std::string GnuplotHead(const std::string& script_path, const std::string& output,
                        const std::string& title, const std::string& note,
                        const std::string& y_label, int height);
/// Saves script(png_path) as `script_path`, then runs `gnuplot` on a copy of the script
/// that draws into the PNG's temporary, which then takes the PNG's name (an interrupted or
/// failed plot leaves no half-drawn PNG). False when gnuplot does not start; throws
/// std::runtime_error when it fails.
bool DrawGnuplot(const std::string& gnuplot, const std::string& script_path,
                 const std::string& png_path,
                 const std::function<std::string(const std::string& output)>& script);
/// The gnuplot executable on PATH ("" when none).
std::string GnuplotExecutable();

/// True when a gnuplot executable is on PATH.
bool GnuplotAvailable();

/// Writes `png_path` (1200 x 800 px) and its script `png_path` with ".gp" in place of
/// ".png". A spec whose every y is undefined (NaN) is drawn as a plot that says so
/// (PlotSpec::empty_text). Returns false, writing nothing, when gnuplot is not installed.
/// Throws std::runtime_error when gnuplot fails on the script.
bool WritePlot(const PlotSpec& spec, const std::string& png_path);

/// One series of a bar chart: one bar per category (value[i] over category i) with the
/// interval [lo[i], hi[i]] drawn as a whisker. A NaN value draws no bar, a NaN end no
/// whisker.
struct BarSeries {
  std::string label;  ///< in the key, e.g. "first order"
  std::vector<double> value;
  std::vector<double> lo;
  std::vector<double> hi;
};

struct BarChartSpec {
  std::string title;
  std::string y_label;  ///< with its unit
  /// The groups along x, left to right (e.g. the factors); each holds one bar per series.
  std::vector<std::string> categories;
  std::vector<BarSeries> series;  ///< e.g. "first order" and "total effect"
  std::string note;               ///< small text under the title
  /// Range of the y axis; NaN ends are set by the data (the axis always includes 0).
  double y_min{std::numeric_limits<double>::quiet_NaN()};
  double y_max{std::numeric_limits<double>::quiet_NaN()};
};

/// Writes the grouped bar chart `png_path` (1200 x 800 px) and its script (".gp" in place
/// of ".png"), as WritePlot does: returns false, writing nothing, when gnuplot is not
/// installed; throws std::runtime_error when gnuplot fails on the script. Throws
/// std::invalid_argument when a series does not have one value, lo and hi per category
/// or there are no categories or no series.
bool WriteBarChart(const BarChartSpec& spec, const std::string& png_path);

}  // namespace deltabench::bench
