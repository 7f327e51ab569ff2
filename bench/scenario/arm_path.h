#pragma once

// The end-effector path a scenario plans in the arm frame A, and its joint-limit reserve:
// whether the planned motion stays inside the arm's reach with margin, computed from the
// references and the kinematics alone (no flight).

#include <Eigen/Core>
#include <optional>

#include "bench/scenario/scenario_config.h"

namespace deltabench::bench {

/// The tightest point of a planned end-effector path.
struct ArmPathReserve {
  /// -, the smallest joint-limit reserve over the path (kinematics::JointReserve: the distance
  /// to the nearest servo bound as a fraction of the joint range); negative outside the
  /// bounds; NaN when some point cannot be reached at all (then `reachable` is false)
  double reserve{0.0};
  bool reachable{true};
  double t{0.0};                                   ///< s, where it is smallest
  Eigen::Vector3d p_AE{Eigen::Vector3d::Zero()};   ///< m, A, the desired position there
  Eigen::Vector3d q{Eigen::Vector3d::Zero()};      ///< rad, its joint angles
  int joint{0};                                    ///< the joint at its nearest bound
  int samples{0};                                  ///< points checked
};

/// The desired end-effector position in A at time t of `config` with the base exactly on its
/// reference (level at the reference yaw): the effector reference itself for
/// effector_trajectory.frame = arm, R_z(yaw)^T (p_E - p_WB,ref - R_z(yaw) arm.mount) for
/// frame = world.
Eigen::Vector3d PlannedEffectorInArm(const ScenarioConfig& config, double t);

/// The reserve of the planned path over [0, episode.duration] sampled every `step` [s].
/// Zero reserve without an arm (reachable false).
ArmPathReserve PlannedPathReserve(const ScenarioConfig& config, double step = 0.005);

}  // namespace deltabench::bench
