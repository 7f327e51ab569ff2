// The map of a failure envelope (bench/studies/envelope.h), drawn by gnuplot the way
// bench/io/plot.cc draws line plots: script beside the PNG, data inline, PNG published
// only when gnuplot succeeded.

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/io/plot.h"
#include "bench/studies/envelope.h"
#include "common/number_text.h"

namespace deltabench::bench {

bool WriteEnvelopeMap(const EnvelopeResult& result, const EnvelopeMapSpec& spec,
                      const std::string& png_path) {
  const std::string gnuplot = GnuplotExecutable();
  if (gnuplot.empty()) return false;
  const std::string script_path = GnuplotScriptPath(png_path);

  // the leaves (centre, half sides, p) and the contour's polylines, blank-line separated
  std::ostringstream leaves;
  for (const EnvelopeCell& c : result.cells) {
    if (!c.leaf) continue;
    leaves << GnuplotNumber(0.5 * (c.x0 + c.x1)) << " " << GnuplotNumber(0.5 * (c.y0 + c.y1)) << " "
           << GnuplotNumber(0.5 * (c.x1 - c.x0)) << " " << GnuplotNumber(0.5 * (c.y1 - c.y0)) << " "
           << GnuplotNumber(c.p) << "\n";
  }
  std::ostringstream contour;
  const auto lines = ContourLines(result, 0.5);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (k > 0) contour << "\n";
    for (const std::array<double, 2>& p : lines[k]) {
      contour << GnuplotNumber(p[0]) << " " << GnuplotNumber(p[1]) << "\n";
    }
  }

  const auto script = [&](const std::string& output) {
    std::ostringstream gp;
    gp << GnuplotHead(script_path, output, spec.title, spec.note, spec.y_label, 900)
       << "set xlabel " << GnuplotQuote(spec.x_label) << " noenhanced\n"
       << "set xrange [" << GnuplotNumber(result.x.lo) << ":" << GnuplotNumber(result.x.hi) << "]\n"
       << "set yrange [" << GnuplotNumber(result.y.lo) << ":" << GnuplotNumber(result.y.hi) << "]\n"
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
  return DrawGnuplot(gnuplot, script_path, png_path, script);
}

}  // namespace deltabench::bench
