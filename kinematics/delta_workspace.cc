#include "kinematics/delta_workspace.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deltabench::kinematics {
namespace {

DeltaGeometry Unbounded(const DeltaGeometry& g) {
  DeltaGeometry open = g;
  open.q_min = -M_PI;
  open.q_max = M_PI;
  return open;
}

// every point of the circle of radius rho at height z has a reserve >= reserve
bool CircleHolds(const DeltaKinematics& open, const DeltaGeometry& g, double z, double rho,
                 double reserve, int azimuths) {
  const int n = rho > 0.0 ? std::max(azimuths, 1) : 1;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
    const Eigen::Vector3d p(rho * std::cos(a), rho * std::sin(a), z);
    if (!open.InWorkspace(p)) return false;
    const std::optional<Eigen::Vector3d> q = open.TryInverse(p);
    if (!q || JointReserve(g, *q) < reserve) return false;
  }
  return true;
}

}  // namespace

Eigen::Vector3d JointReserves(const DeltaGeometry& g, const Eigen::Vector3d& q) {
  const double range = g.q_max - g.q_min;
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) r(i) = std::min(q(i) - g.q_min, g.q_max - q(i)) / range;
  return r;
}

double JointReserve(const DeltaGeometry& g, const Eigen::Vector3d& q) {
  return JointReserves(g, q).minCoeff();
}

std::optional<Eigen::Vector3d> UnboundedInverse(const DeltaGeometry& g, const Eigen::Vector3d& p_AE) {
  const DeltaKinematics open(Unbounded(g));
  if (!open.InWorkspace(p_AE)) return std::nullopt;
  return open.TryInverse(p_AE);
}

std::optional<double> ReserveAt(const DeltaGeometry& g, const Eigen::Vector3d& p_AE) {
  const std::optional<Eigen::Vector3d> q = UnboundedInverse(g, p_AE);
  if (!q) return std::nullopt;
  return JointReserve(g, *q);
}

double LateralReach(const DeltaGeometry& g, double z, double reserve, const WorkspaceScan& scan) {
  const DeltaKinematics open(Unbounded(g));
  if (!CircleHolds(open, g, z, 0.0, reserve, scan.azimuths)) return 0.0;
  const double limit = g.upper_arm + g.lower_arm + g.base_radius;
  double lo = 0.0;
  double hi = lo + scan.radius_step;
  while (hi <= limit && CircleHolds(open, g, z, hi, reserve, scan.azimuths)) {
    lo = hi;
    hi += scan.radius_step;
  }
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (CircleHolds(open, g, z, mid, reserve, scan.azimuths) ? lo : hi) = mid;
  }
  return lo;
}

std::vector<WorkspaceRow> WorkspaceTable(const DeltaGeometry& g, const WorkspaceScan& scan) {
  std::vector<WorkspaceRow> rows;
  const double bottom = -(g.upper_arm + g.lower_arm);
  const long n = static_cast<long>(std::floor(-bottom / scan.z_step));
  for (long k = 0; k <= n; ++k) {
    const double z = -static_cast<double>(k) * scan.z_step;
    WorkspaceRow row;
    row.z = z;
    row.axis_reserve = ReserveAt(g, Eigen::Vector3d(0.0, 0.0, z));
    if (!row.axis_reserve || *row.axis_reserve < 0.0) continue;
    row.radius = LateralReach(g, z, 0.0, scan);
    row.radius_reserve = LateralReach(g, z, scan.reserve, scan);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace deltabench::kinematics
