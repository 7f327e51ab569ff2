#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <vector>

#include <Eigen/Core>

#include "wind/wind_config.h"
#include "wind/wind_field.h"

namespace deltabench::wind {

/// Where the probe is at a time: position [m] and velocity [m/s], world frame.
struct ProbeState {
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_W{Eigen::Vector3d::Zero()};
};

/// A probe path: state at time t [s].
using ProbePath = std::function<ProbeState(double t)>;

/// A probe standing still at p_W.
ProbePath FixedPoint(const Eigen::Vector3d& p_W);
/// A probe moving at constant velocity v_W from p0_W at t = 0.
ProbePath StraightLine(const Eigen::Vector3d& p0_W, const Eigen::Vector3d& v_W);

/// One sample of a wind series.
struct WindSample {
  double t{0.0};                                 ///< s
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< m, probe position
  Eigen::Vector3d w_W{Eigen::Vector3d::Zero()};  ///< m/s, wind at the probe
};

/// Drives `field` along `path` as the physics would: for tick k = 0..steps-1 at t = k dt
/// (integer counter), Advance(t, p, v) then VelocityAt(t, p); keeps every `every`-th tick
/// (k % every == 0). Throws std::invalid_argument for dt <= 0, steps < 0 or every < 1.
std::vector<WindSample> RecordWind(WindField& field, double dt, std::int64_t steps,
                                   const ProbePath& path, std::int64_t every = 1);

/// Builds the episode's wind with MakeWindField(config, dt, seed) and records
/// round(duration / dt) ticks along `path` (see above).
std::vector<WindSample> RecordWind(const WindConfig& config, double dt, std::uint64_t seed,
                                   double duration, const ProbePath& path, std::int64_t every = 1);

/// Writes the series as CSV with the header
/// "t_s,x_m,y_m,z_m,wind_x_mps,wind_y_mps,wind_z_mps" (world frame, ENU), values in %.9g.
void WriteWindCsv(std::ostream& out, const std::vector<WindSample>& series);

}  // namespace deltabench::wind
