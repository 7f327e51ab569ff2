#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "bench/episode/metrics.h"
#include "bench/scenario/scenario_config.h"
#include "kinematics/delta_kinematics.h"
#include "physics/truth_state.h"

namespace deltabench::bench {

/// Tilt [rad] of the body z axis from the world vertical.
double Tilt(const Eigen::Quaterniond& q_WB);

/// Why an episode ends before its duration.
struct Termination {
  EpisodeStatus status{EpisodeStatus::kOk};
  std::string reason;
};

/// The termination checks on the truth after a physics tick, in this order: a non-finite
/// state, tilt past episode.max_tilt, ground contact, the base farther than
/// episode.max_position_error from `p_ref` (the reference of the last control step), speed
/// past episode.max_speed, and (when `kin` is given: an arm) a singular or out-of-range
/// linkage. Empty when the episode flies on.
std::optional<Termination> CheckTermination(const physics::TruthState& s, double tilt,
                                            const Eigen::Vector3d& p_ref,
                                            const EpisodeConfig& limits,
                                            const kinematics::DeltaKinematics* kin);

}  // namespace deltabench::bench
