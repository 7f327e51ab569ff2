#include "bench/io/plot.h"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "bench/io/atomic_file.h"
#include "bench/io/subprocess.h"
#include "common/number_text.h"

namespace deltabench::bench {
namespace {

std::string GnuplotPath() { return FindOnPath("gnuplot"); }

}  // namespace

std::string GnuplotLiteral(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') {
      out += '\\';
    }
    out += c;
  }
  return out;
}

std::string GnuplotQuote(const std::string& s) {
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

std::string GnuplotNumber(double v) {
  return std::isfinite(v) ? FormatDouble(v) : std::string("NaN");
}

std::string GnuplotScriptPath(const std::string& png_path) {
  std::string script_path = png_path;
  if (script_path.size() > 4 && script_path.compare(script_path.size() - 4, 4, ".png") == 0) {
    script_path.resize(script_path.size() - 4);
  }
  return script_path + ".gp";
}

bool DrawGnuplot(const std::string& gnuplot, const std::string& script_path,
                 const std::string& png_path,
                 const std::function<std::string(const std::string&)>& script) {
  WriteFileAtomic(script_path, script(png_path));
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

std::string GnuplotHead(const std::string& script_path, const std::string& output,
                        const std::string& title, const std::string& note,
                        const std::string& y_label, int height) {
  std::ostringstream gp;
  gp << "# drawn by deltabench; redraw with: gnuplot " << script_path << "\n"
     << "set terminal pngcairo size 1200," << height
     << " enhanced font 'DejaVu Sans,14' linewidth 2\n"
     << "set output " << GnuplotQuote(output) << "\n"
     << "set encoding utf8\n"
     << "set title " << GnuplotQuote(GnuplotLiteral(title))
     << (note.empty() ? std::string()
                      : ".\"\\n\"." + GnuplotQuote("{/*0.8 " + GnuplotLiteral(note) + "}"))
     << "\n"
     << "set ylabel " << GnuplotQuote(y_label) << " noenhanced\n";
  return gp.str();
}

namespace {

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

}  // namespace

std::string GnuplotExecutable() { return GnuplotPath(); }

bool GnuplotAvailable() { return !GnuplotPath().empty(); }

bool WritePlot(const PlotSpec& spec, const std::string& png_path) {
  const std::string gnuplot = GnuplotPath();
  if (gnuplot.empty()) return false;
  const std::string script_path = GnuplotScriptPath(png_path);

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
  bool error_lines_only = true;
  for (const PlotSeries& s : spec.series) {
    error_lines_only = error_lines_only && s.style == PlotSeries::Style::kErrorLines;
  }
  const double dodge = spec.series.size() > 1 && error_lines_only ? 0.012 * span : 0.0;
  // gnuplot refuses a plot whose every y is undefined ("all points y value undefined!"): such
  // a plot gets a fixed y range and says in its middle that it has nothing to show
  bool any_value = false;
  for (const PlotSeries& s : spec.series) {
    for (const double y : s.y) any_value = any_value || std::isfinite(y);
  }
  const double pad = spec.x_categories.empty() ? 0.06 * span : 0.5;

  // the script as saved (drawing png_path) and as run (drawing the PNG's temporary)
  const auto script = [&](const std::string& output) {
    std::ostringstream gp;
    gp << GnuplotHead(script_path, output, spec.title, spec.note, spec.y_label, 800)
       << "set xlabel " << GnuplotQuote(spec.x_label) << " noenhanced\n"
       << "set grid ytics lc rgb '#d0d0d0' lw 1\n"
       << (spec.key_inside ? "set key inside left top box opaque\n"
                           : "set key outside right top box opaque\n")
       << "set border 3\nset xtics nomirror\nset ytics nomirror\n"
       << (any_value ? "set yrange [0:*]\n" : "set yrange [0:1]\n") << "set xrange ["
       << GnuplotNumber(x_min - pad) << ":" << GnuplotNumber(x_max + pad) << "]\n"
       << "set bars 2\n";
    if (!any_value) {
      gp << "set label 1 " << GnuplotQuote(GnuplotLiteral(spec.empty_text))
         << " at graph 0.5,0.5 center font ',18'\n";
    }
    if (!spec.x_categories.empty()) {
      gp << "set xtics (";
      for (std::size_t i = 0; i < spec.x_categories.size(); ++i) {
        gp << (i ? ", " : "") << GnuplotQuote(spec.x_categories[i]) << " " << i;
      }
      gp << ")\n";
    }
    for (std::size_t k = 0; k < spec.series.size(); ++k) {
      const PlotSeries& s = spec.series[k];
      const double offset =
          dodge * (static_cast<double>(k) - 0.5 * static_cast<double>(spec.series.size() - 1));
      gp << "$s" << k << " << EOD\n";
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        gp << GnuplotNumber(s.x[i] + offset) << " " << GnuplotNumber(s.y[i]) << " " << GnuplotNumber(s.lo[i]) << " "
           << GnuplotNumber(s.hi[i]) << "\n";
      }
      gp << "EOD\n";
    }
    gp << "plot ";
    for (std::size_t k = 0; k < spec.series.size(); ++k) {
      gp << (k ? ", \\\n     " : "") << "$s" << k;
      switch (spec.series[k].style) {
        case PlotSeries::Style::kErrorLines:
          gp << " using 1:2:3:4 with yerrorlines lw 2 pt " << (5 + 2 * (k % 4)) << " ps 1.3";
          break;
        case PlotSeries::Style::kPoints:
          gp << " using 1:2 with points pt 7 ps 1.0";
          break;
        case PlotSeries::Style::kSteps:
          gp << " using 1:2 with steps lw 3";
          break;
      }
      gp << " lc rgb '" << kColours[k % 8] << "' title " << GnuplotQuote(spec.series[k].label)
         << " noenhanced";
    }
    gp << "\n";
    return gp.str();
  };
  return DrawGnuplot(gnuplot, script_path, png_path, script);
}

namespace {

void CheckBarChart(const BarChartSpec& spec) {
  if (spec.categories.empty() || spec.series.empty()) {
    throw std::invalid_argument("bar chart needs categories and series");
  }
  const std::size_t groups = spec.categories.size();
  for (const BarSeries& s : spec.series) {
    if (s.value.size() != groups || s.lo.size() != groups || s.hi.size() != groups) {
      throw std::invalid_argument("bar chart series '" + s.label + "' needs " +
                                  std::to_string(groups) + " values, lo and hi");
    }
  }
}

// The y range of a bar chart and the decimals of the value labels.
struct BarScale {
  double y_lo{0.0};
  double y_hi{0.0};
  int decimals{0};
};

// The y range: what the data reach, 0 included, with room above for the value labels
// (unless the spec fixes it); the value over each bar with the decimals that resolve
// about 1/1000 of the range.
BarScale BarScaleOf(const BarChartSpec& spec) {
  BarScale b;
  for (const BarSeries& s : spec.series) {
    for (const auto* v : {&s.value, &s.lo, &s.hi}) {
      for (const double x : *v) {
        if (!std::isfinite(x)) continue;
        b.y_lo = std::min(b.y_lo, x);
        b.y_hi = std::max(b.y_hi, x);
      }
    }
  }
  const double y_span = b.y_hi > b.y_lo ? b.y_hi - b.y_lo : 1.0;
  if (b.y_lo < 0.0) b.y_lo -= 0.04 * y_span;
  b.y_hi += 0.1 * y_span;
  if (std::isfinite(spec.y_min)) b.y_lo = spec.y_min;
  if (std::isfinite(spec.y_max)) b.y_hi = spec.y_max;
  b.decimals = std::clamp(
      static_cast<int>(std::ceil(-std::log10(b.y_hi > b.y_lo ? b.y_hi - b.y_lo : 1.0))) + 2, 0, 12);
  return b;
}

// The label over a bar: its value, quoted ("" for none), never "-0.000".
std::string BarLabel(double v, int decimals) {
  if (!std::isfinite(v)) return std::string("\"\"");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string text = buf;
  if (text.find_first_of("123456789") == std::string::npos && text[0] == '-') {
    text.erase(0, 1);  // no "-0.000"
  }
  return "\"" + text + "\"";
}

// The data block $bK of series k: per group x, value, lo, hi, the height of the value's
// label (above bar and whisker), label.
std::string BarData(const BarChartSpec& spec, std::size_t k, double slot, int decimals) {
  const std::size_t bars = spec.series.size();
  const BarSeries& s = spec.series[k];
  const double offset = slot * (static_cast<double>(k) - 0.5 * static_cast<double>(bars - 1));
  std::ostringstream gp;
  gp << "$b" << k << " << EOD\n";
  for (std::size_t i = 0; i < spec.categories.size(); ++i) {
    double top = s.value[i];
    if (std::isfinite(s.hi[i])) top = std::isfinite(top) ? std::max(top, s.hi[i]) : s.hi[i];
    gp << GnuplotNumber(static_cast<double>(i) + offset) << " " << GnuplotNumber(s.value[i]) << " "
       << GnuplotNumber(s.lo[i]) << " " << GnuplotNumber(s.hi[i]) << " "
       << GnuplotNumber(std::max(top, 0.0)) << " " << BarLabel(s.value[i], decimals) << "\n";
  }
  gp << "EOD\n";
  return gp.str();
}

std::string BarChartScript(const BarChartSpec& spec, const std::string& script_path,
                           const std::string& output, const BarScale& scale) {
  const std::size_t groups = spec.categories.size();
  const std::size_t bars = spec.series.size();
  // group i is centred on x = i; its bars share 80 % of the unit gap
  const double slot = 0.8 / static_cast<double>(bars);
  std::ostringstream gp;
  gp << GnuplotHead(script_path, output, spec.title, spec.note, spec.y_label, 800)
     << "set grid ytics lc rgb '#d0d0d0' lw 1\n"
     << "set key outside bottom center horizontal noenhanced\n"
     << "set border 3\nset xtics nomirror scale 0\nset ytics nomirror\n"
     << "set xzeroaxis lt -1 lw 1\n"
     << "set style fill solid 0.75 border -1\n"
     << "set boxwidth " << GnuplotNumber(0.9 * slot) << " absolute\n"
     << "set bars 1.5\n"
     << "set xrange [-0.6:" << GnuplotNumber(static_cast<double>(groups) - 0.4) << "]\n"
     << "set yrange [" << GnuplotNumber(scale.y_lo) << ":" << GnuplotNumber(scale.y_hi) << "]\n"
     << "set xtics (";
  for (std::size_t i = 0; i < groups; ++i) {
    gp << (i ? ", " : "") << GnuplotQuote(GnuplotLiteral(spec.categories[i])) << " " << i;
  }
  gp << ")\n";
  for (std::size_t k = 0; k < bars; ++k) gp << BarData(spec, k, slot, scale.decimals);
  gp << "plot ";
  for (std::size_t k = 0; k < bars; ++k) {
    gp << (k ? ", \\\n     " : "") << "$b" << k << " using 1:2 with boxes lc rgb '"
       << kColours[k % 8] << "' title " << GnuplotQuote(spec.series[k].label) << " noenhanced";
  }
  for (std::size_t k = 0; k < bars; ++k) {
    gp << ", \\\n     $b" << k
       << " using 1:2:3:4 with yerrorbars pt -1 lw 1.5 lc rgb '#202020' notitle";
    gp << ", \\\n     $b" << k
       << " using 1:5:6 with labels offset 0,0.8 font ',11' noenhanced notitle";
  }
  gp << "\n";
  return gp.str();
}

}  // namespace

bool WriteBarChart(const BarChartSpec& spec, const std::string& png_path) {
  CheckBarChart(spec);
  const std::string gnuplot = GnuplotPath();
  if (gnuplot.empty()) return false;
  const std::string script_path = GnuplotScriptPath(png_path);
  const BarScale scale = BarScaleOf(spec);
  // the script as saved (drawing png_path) and as run (drawing the PNG's temporary)
  const auto script = [&](const std::string& output) {
    return BarChartScript(spec, script_path, output, scale);
  };
  return DrawGnuplot(gnuplot, script_path, png_path, script);
}

}  // namespace deltabench::bench
