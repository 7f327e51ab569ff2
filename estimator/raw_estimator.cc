#include "estimator/raw_estimator.h"

#include <cmath>

namespace deltabench::estimator {

void RawEstimator::Reset() {
  estimate_ = StateEstimate();
  have_pose_ = false;
}

bool RawEstimator::Start(const StartState& start) {
  const bool finite = std::isfinite(start.stamp) && start.p_WB.allFinite() &&
                      start.v_WB.allFinite() && start.q_WB.coeffs().allFinite();
  if (have_pose_ || !finite) return false;
  // as if a pose at start.stamp had arrived with the start's velocity
  estimate_.stamp = start.stamp;
  estimate_.p_WB = start.p_WB;
  estimate_.v_WB = start.v_WB;
  estimate_.q_WB = start.q_WB.normalized();
  estimate_.valid = true;
  have_pose_ = true;
  return true;
}

void RawEstimator::OnImu(const ImuInput& imu) { estimate_.omega_B = imu.omega_B; }

void RawEstimator::OnPose(const PoseInput& pose) {
  if (pose.has_velocity) {
    estimate_.v_WB = pose.v_WB;
  } else if (have_pose_ && pose.stamp > estimate_.stamp) {
    estimate_.v_WB = (pose.p_WB - estimate_.p_WB) / (pose.stamp - estimate_.stamp);
  } else if (!have_pose_) {
    estimate_.v_WB.setZero();
  }
  estimate_.stamp = pose.stamp;
  estimate_.p_WB = pose.p_WB;
  if (pose.has_attitude) {
    estimate_.q_WB = pose.q_WB;
  }
  estimate_.valid = true;
  have_pose_ = true;
}

}  // namespace deltabench::estimator
