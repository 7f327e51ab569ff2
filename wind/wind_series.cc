#include "wind/wind_series.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "wind/wind_factory.h"

namespace deltabench::wind {

ProbePath FixedPoint(const Eigen::Vector3d& p_W) {
  return [p_W](double /*t*/) { return ProbeState{p_W, Eigen::Vector3d::Zero()}; };
}

ProbePath StraightLine(const Eigen::Vector3d& p0_W, const Eigen::Vector3d& v_W) {
  return [p0_W, v_W](double t) { return ProbeState{Eigen::Vector3d(p0_W + t * v_W), v_W}; };
}

std::vector<WindSample> RecordWind(WindField& field, double dt, std::int64_t steps,
                                   const ProbePath& path, std::int64_t every) {
  if (!(dt > 0.0) || steps < 0 || every < 1) {
    throw std::invalid_argument("wind series: needs dt > 0, steps >= 0, every >= 1");
  }
  std::vector<WindSample> out;
  out.reserve(static_cast<size_t>(steps / every + 1));
  for (std::int64_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const ProbeState s = path(t);
    field.Advance(t, s.p_W, s.v_W);
    const Eigen::Vector3d w_W = field.VelocityAt(t, s.p_W);
    if (k % every == 0) out.push_back(WindSample{t, s.p_W, w_W});
  }
  return out;
}

std::vector<WindSample> RecordWind(const WindConfig& config, double dt, std::uint64_t seed,
                                   double duration, const ProbePath& path, std::int64_t every) {
  if (!(duration >= 0.0) || !std::isfinite(duration)) {
    throw std::invalid_argument("wind series: duration " + std::to_string(duration) +
                                " s must be finite and >= 0");
  }
  auto field = MakeWindField(config, dt, seed);
  const auto steps = static_cast<std::int64_t>(std::llround(duration / dt));
  return RecordWind(*field, dt, steps, path, every);
}

void WriteWindCsv(std::ostream& out, const std::vector<WindSample>& series) {
  out << "t_s,x_m,y_m,z_m,wind_x_mps,wind_y_mps,wind_z_mps\n";
  char line[256];
  for (const WindSample& s : series) {
    std::snprintf(line, sizeof(line), "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t, s.p_W.x(),
                  s.p_W.y(), s.p_W.z(), s.w_W.x(), s.w_W.y(), s.w_W.z());
    out << line;
  }
}

}  // namespace deltabench::wind
