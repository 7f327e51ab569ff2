// The map of a failure envelope (bench/robustness/envelope.h), drawn by gnuplot the way
// bench/io/plot.cc draws line plots: script beside the PNG, data inline, PNG published
// only when gnuplot succeeded.

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/io/atomic_file.h"
#include "bench/io/subprocess.h"
#include "bench/robustness/envelope.h"
#include "common/number_text.h"

namespace deltabench::bench {
namespace {

// text shown literally by gnuplot's enhanced-text mode (its markup characters escaped)
std::string Literal(const std::string& s) {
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
std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string Number(double v) {
  return std::isfinite(v) ? FormatDouble(v) : std::string("NaN");
}

}  // namespace

bool WriteEnvelopeMap(const EnvelopeResult& result, const EnvelopeMapSpec& spec,
                      const std::string& png_path) {
  const std::string gnuplot = FindOnPath("gnuplot");
  if (gnuplot.empty()) return false;
  std::string script_path = png_path;
  if (script_path.size() > 4 && script_path.compare(script_path.size() - 4, 4, ".png") == 0) {
    script_path.resize(script_path.size() - 4);
  }
  script_path += ".gp";

  // the leaves (centre, half sides, p) and the contour's polylines, blank-line separated
  std::ostringstream leaves;
  for (const EnvelopeCell& c : result.cells) {
    if (!c.leaf) continue;
    leaves << Number(0.5 * (c.x0 + c.x1)) << " " << Number(0.5 * (c.y0 + c.y1)) << " "
           << Number(0.5 * (c.x1 - c.x0)) << " " << Number(0.5 * (c.y1 - c.y0)) << " "
           << Number(c.p) << "\n";
  }
  std::ostringstream contour;
  const auto lines = ContourLines(result, 0.5);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (k > 0) contour << "\n";
    for (const std::array<double, 2>& p : lines[k]) {
      contour << Number(p[0]) << " " << Number(p[1]) << "\n";
    }
  }

  const auto script = [&](const std::string& output) {
    std::ostringstream gp;
    gp << "# drawn by deltabench; redraw with: gnuplot " << script_path << "\n"
       << "set terminal pngcairo size 1200,900 enhanced font 'DejaVu Sans,14' linewidth 2\n"
       << "set output " << Quoted(output) << "\n"
       << "set encoding utf8\n"
       << "set title " << Quoted(Literal(spec.title))
       << (spec.note.empty() ? std::string()
                             : ".\"\\n\"." + Quoted("{/*0.8 " + Literal(spec.note) + "}"))
       << "\n"
       << "set xlabel " << Quoted(spec.x_label) << " noenhanced\n"
       << "set ylabel " << Quoted(spec.y_label) << " noenhanced\n"
       << "set xrange [" << Number(result.x.lo) << ":" << Number(result.x.hi) << "]\n"
       << "set yrange [" << Number(result.y.lo) << ":" << Number(result.y.hi) << "]\n"
       << "set cbrange [0:1]\n"
       << "set cblabel 'failure probability'\n"
       << "set palette defined (0 '#e5f5e0', 0.3 '#a1d99b', 0.5 '#fed976', 0.7 '#fc4e2a', "
          "1 '#67000d')\n"
       << "set bmargin 7\n"
       << "set key at screen 0.5, screen 0.035 center horizontal box opaque\n"
       << "set tics out nomirror\n"
       << "$leaves << EOD\n"
       << leaves.str() << "EOD\n"
       << "$contour << EOD\n"
       << contour.str() << "EOD\n"
       << "plot $leaves using 1:2:3:4:5 with boxxyerror fs solid 1.0 noborder "
          "fc palette notitle, \\\n"
       << "     $leaves using 1:2:3:4 with boxxyerror fs empty lw 0.4 lc rgb '#505050' "
          "title 'cells (finer where refined)', \\\n"
       << "     $contour using 1:2 with lines lw 4 lc rgb '#000000' title '50 % contour'\n";
    return gp.str();
  };
  WriteFileAtomic(script_path, script(png_path));

  // gnuplot draws into the PNG's temporary, which takes the PNG's name only on success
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
