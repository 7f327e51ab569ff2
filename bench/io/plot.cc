#include "bench/io/plot.h"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "bench/io/atomic_file.h"
#include "bench/io/subprocess.h"
#include "common/number_text.h"

namespace deltabench::bench {
namespace {

std::string GnuplotPath() { return FindOnPath("gnuplot"); }

// text shown literally by gnuplot's enhanced-text mode (its markup characters escaped)
std::string EnhancedLiteral(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') {
      out += '\\';
    }
    out += c;
  }
  return out;
}

// a gnuplot string literal in single quotes
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string Num(double v) { return std::isfinite(v) ? FormatDouble(v) : std::string("NaN"); }

}  // namespace

bool GnuplotAvailable() { return !GnuplotPath().empty(); }

bool WritePlot(const PlotSpec& spec, const std::string& png_path) {
  const std::string gnuplot = GnuplotPath();
  if (gnuplot.empty()) return false;
  std::string script_path = png_path;
  if (script_path.size() > 4 && script_path.compare(script_path.size() - 4, 4, ".png") == 0) {
    script_path.resize(script_path.size() - 4);
  }
  script_path += ".gp";

  // dodge the series sideways so that their error bars do not hide each other
  double x_min = INFINITY;
  double x_max = -INFINITY;
  for (const PlotSeries& s : spec.series) {
    for (const double x : s.x) {
      x_min = std::min(x_min, x);
      x_max = std::max(x_max, x);
    }
  }
  const double span = std::isfinite(x_max - x_min) && x_max > x_min ? x_max - x_min : 1.0;
  const double dodge = spec.series.size() > 1 ? 0.012 * span : 0.0;
  const double pad = spec.x_categories.empty() ? 0.06 * span : 0.5;

  // the script as saved (drawing png_path) and as run (drawing the PNG's temporary)
  const auto script = [&](const std::string& output) {
    std::ostringstream gp;
    gp << "# drawn by deltabench; redraw with: gnuplot " << script_path << "\n"
       << "set terminal pngcairo size 1200,800 enhanced font 'DejaVu Sans,14' linewidth 2\n"
       << "set output " << Quote(output) << "\n"
       << "set encoding utf8\n"
       << "set title " << Quote(EnhancedLiteral(spec.title))
       << (spec.note.empty() ? std::string()
                             : ".\"\\n\"." + Quote("{/*0.8 " + EnhancedLiteral(spec.note) + "}"))
       << "\n"
       << "set xlabel " << Quote(spec.x_label) << " noenhanced\n"
       << "set ylabel " << Quote(spec.y_label) << " noenhanced\n"
       << "set grid ytics lc rgb '#d0d0d0' lw 1\n"
       << "set key outside right top box opaque\n"
       << "set border 3\nset xtics nomirror\nset ytics nomirror\n"
       << "set yrange [0:*]\n"
       << "set xrange [" << Num(x_min - pad) << ":" << Num(x_max + pad) << "]\n"
       << "set bars 2\n";
    if (!spec.x_categories.empty()) {
      gp << "set xtics (";
      for (std::size_t i = 0; i < spec.x_categories.size(); ++i) {
        gp << (i ? ", " : "") << Quote(spec.x_categories[i]) << " " << i;
      }
      gp << ")\n";
    }
    for (std::size_t k = 0; k < spec.series.size(); ++k) {
      const PlotSeries& s = spec.series[k];
      const double offset =
          dodge * (static_cast<double>(k) - 0.5 * static_cast<double>(spec.series.size() - 1));
      gp << "$s" << k << " << EOD\n";
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        gp << Num(s.x[i] + offset) << " " << Num(s.y[i]) << " " << Num(s.lo[i]) << " "
           << Num(s.hi[i]) << "\n";
      }
      gp << "EOD\n";
    }
    gp << "plot ";
    static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                     "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
    for (std::size_t k = 0; k < spec.series.size(); ++k) {
      gp << (k ? ", \\\n     " : "") << "$s" << k << " using 1:2:3:4 with yerrorlines lw 2 pt "
         << (5 + 2 * (k % 4)) << " ps 1.3 lc rgb '" << kColours[k % 8] << "' title "
         << Quote(spec.series[k].label) << " noenhanced";
    }
    gp << "\n";
    return gp.str();
  };
  WriteFileAtomic(script_path, script(png_path));

  // gnuplot on a copy of the script that draws into the PNG's temporary, which then takes
  // the PNG's name (an interrupted or failed plot leaves no half-drawn PNG)
  const std::string png_temporary = png_path + kTemporarySuffix;
  const std::string run_script = script_path + kTemporarySuffix;
  WriteFileAtomic(run_script, script(png_temporary));
  const ToolRun run = RunTool({gnuplot, run_script}, script_path + ".log");
  std::remove(run_script.c_str());
  if (!run.started) {
    std::remove(png_temporary.c_str());
    return false;
  }
  if (!run.ok) {
    std::remove(png_temporary.c_str());
    throw std::runtime_error("gnuplot failed on " + script_path + ": " + run.log);
  }
  PublishFile(png_temporary, png_path);
  return true;
}

}  // namespace deltabench::bench
