#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "kinematics/delta_kinematics.h"

namespace deltabench::kinematics {

// The delta arm's workspace within its joint limits, with a reserve: how far a pose is from
// the servo bounds as a fraction of the joint range, and how far the platform can move
// sideways at a height while every joint keeps a given reserve. Frame A and q as
// DeltaKinematics.

/// The joint-limit reserve of q: the smallest distance of a joint angle to its nearest
/// bound, as a fraction of the joint range q_max - q_min (0.5 at mid-range, 0 at a bound,
/// negative outside).
[[nodiscard]] double JointReserve(const DeltaGeometry& geometry, const Eigen::Vector3d& q);

/// Per joint, the same reserve (each joint's distance to its nearest bound / range).
[[nodiscard]] Eigen::Vector3d JointReserves(const DeltaGeometry& geometry, const Eigen::Vector3d& q);

/// The joint angles of p_AE [m, A] on the elbow-out branch ignoring the servo bounds
/// (DeltaKinematics::Inverse with the bounds opened to ±pi), or nullopt when the arms cannot
/// reach p_AE at all or the pose is singular.
[[nodiscard]] std::optional<Eigen::Vector3d> UnboundedInverse(const DeltaGeometry& geometry,
                                                              const Eigen::Vector3d& p_AE);

/// JointReserve at p_AE, or nullopt when UnboundedInverse finds no pose.
[[nodiscard]] std::optional<double> ReserveAt(const DeltaGeometry& geometry,
                                              const Eigen::Vector3d& p_AE);

/// One height of the workspace table.
struct WorkspaceRow {
  double z{0.0};  ///< m, height of the platform centre in A (negative: below the arm base)
  /// Reserve on the arm's axis (x = y = 0); nullopt when unreachable.
  std::optional<double> axis_reserve;
  /// m, the largest radius rho such that every point within rho of the axis at this height
  /// is reachable with every joint inside its bounds (reserve >= 0); 0 when the axis point
  /// is not.
  double radius{0.0};
  /// m, the same with every joint keeping at least the requested reserve.
  double radius_reserve{0.0};
};

/// Options of the workspace scan.
struct WorkspaceScan {
  double reserve{0.15};     ///< -, the reserve of radius_reserve (fraction of the range)
  double z_step{0.002};     ///< m, between heights
  double radius_step{0.0005};  ///< m, coarse radial step (refined by bisection to 1e-6 m)
  int azimuths{144};        ///< azimuths checked on each circle (every 2.5° by default)
};

/// The reachable lateral radius at height z [m, A]: the largest rho such that every circle
/// of radius <= rho about the axis (sampled at scan.azimuths azimuths, radii every
/// scan.radius_step, the last one refined) has a reserve >= `reserve`.
[[nodiscard]] double LateralReach(const DeltaGeometry& geometry, double z, double reserve,
                                  const WorkspaceScan& scan = {});

/// The workspace table: every height from the top of the reach to its bottom (where the
/// axis point is reachable within the bounds), scan.z_step apart.
[[nodiscard]] std::vector<WorkspaceRow> WorkspaceTable(const DeltaGeometry& geometry,
                                                       const WorkspaceScan& scan = {});

}  // namespace deltabench::kinematics
