#include "bench/scenario/arm_path.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <memory>

#include "control/trajectory.h"
#include "kinematics/delta_workspace.h"

namespace deltabench::bench {
namespace {

Eigen::Vector3d InArm(const ScenarioConfig& config, const control::Trajectory& base,
                      const control::Trajectory& effector, double t) {
  const control::TrajectorySample e = effector.Sample(t);
  if (config.reference.effector_frame != messages::Reference::EffectorFrame::kWorld) return e.p;
  const control::TrajectorySample b = base.Sample(t);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return R.transpose() * (e.p - b.p) - config.vehicle.arm.mount_B;
}

}  // namespace

Eigen::Vector3d PlannedEffectorInArm(const ScenarioConfig& config, double t) {
  const auto base = control::MakeTrajectory(config.reference.base, "base_trajectory");
  const auto effector = control::MakeTrajectory(config.reference.effector, "effector_trajectory");
  return InArm(config, *base, *effector, t);
}

ArmPathReserve PlannedPathReserve(const ScenarioConfig& config, double step) {
  ArmPathReserve worst;
  if (!config.vehicle.arm.enabled) {
    worst.reachable = false;
    return worst;
  }
  const kinematics::DeltaGeometry& g = config.vehicle.arm.geometry;
  const auto base = control::MakeTrajectory(config.reference.base, "base_trajectory");
  const auto effector = control::MakeTrajectory(config.reference.effector, "effector_trajectory");
  worst.reserve = std::numeric_limits<double>::infinity();
  const long n = static_cast<long>(std::ceil(config.episode.duration / step));
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(static_cast<double>(k) * step, config.episode.duration);
    const Eigen::Vector3d p = InArm(config, *base, *effector, t);
    ++worst.samples;
    const std::optional<Eigen::Vector3d> q = kinematics::UnboundedInverse(g, p);
    if (!q) {
      worst.reachable = false;
      worst.reserve = std::nan("");
      worst.t = t;
      worst.p_AE = p;
      return worst;
    }
    const Eigen::Vector3d r = kinematics::JointReserves(g, *q);
    Eigen::Index joint = 0;
    const double reserve = r.minCoeff(&joint);
    if (reserve < worst.reserve) {
      worst.reserve = reserve;
      worst.t = t;
      worst.p_AE = p;
      worst.q = *q;
      worst.joint = static_cast<int>(joint);
    }
  }
  return worst;
}

}  // namespace deltabench::bench
