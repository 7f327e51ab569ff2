#include "estimator/estimator_support.h"

#include <cmath>

namespace deltabench::estimator {

std::size_t HistoryCapacity(const EstimatorConfig& config) {
  Validate(config);
  return static_cast<std::size_t>(std::ceil(config.fusion_horizon * config.imu_rate_hz * 1.25)) + 4;
}

bool Finite(const ImuInput& imu) {
  return std::isfinite(imu.stamp) && imu.specific_force_B.allFinite() && imu.omega_B.allFinite();
}

bool Finite(const PoseInput& pose) {
  return std::isfinite(pose.stamp) && pose.p_WB.allFinite() &&
         (!pose.has_attitude || pose.q_WB.coeffs().allFinite());
}

bool Finite(const NavState& state) {
  return state.p_WB.allFinite() && state.v_WB.allFinite() && state.q_WB.coeffs().allFinite() &&
         state.gyro_bias_B.allFinite() && state.accel_bias_B.allFinite();
}

FilterInputs::FilterInputs(const EstimatorConfig& config) : history_(HistoryCapacity(config)) {}

void FilterInputs::Clear() {
  history_.Clear();
  newest_ = ImuInput();
  has_imu_ = false;
  waiting_pose_ = PoseInput();
  pose_waiting_ = false;
}

bool FilterInputs::Accepts(const ImuInput& imu) const {
  return Finite(imu) && !(has_imu_ && imu.stamp <= newest_.stamp + kStampTolerance);
}

void FilterInputs::Push(const ImuInput& imu) {
  if (history_.full()) {
    history_.PopFront();
  }
  history_.Push(imu);
  newest_ = imu;
  has_imu_ = true;
}

bool FilterInputs::Defer(const PoseInput& pose) {
  if (!has_imu_ || pose.stamp > newest_.stamp + kStampTolerance) {
    waiting_pose_ = pose;
    pose_waiting_ = true;
    return true;
  }
  return false;
}

const PoseInput* FilterInputs::TakeDuePose() {
  if (pose_waiting_ && waiting_pose_.stamp <= newest_.stamp + kStampTolerance) {
    pose_waiting_ = false;
    return &waiting_pose_;
  }
  return nullptr;
}

NavState FilterInputs::StateAtFirstPose(const PoseInput& pose) {
  NavState state;
  state.t = pose.stamp;
  if (history_.empty()) {
    state.imu = newest_;
    state.imu.stamp = pose.stamp;
  } else {
    state.imu = history_.DropThrough(pose.stamp);
  }
  state.p_WB = pose.p_WB;
  return state;
}

void PublishOutput(const NavState& output, const FilterInputs& inputs, bool initialised,
                   StateEstimate* estimate) {
  estimate->stamp = inputs.has_imu() ? inputs.newest().stamp : -1.0;
  estimate->valid = initialised;
  if (!initialised) {
    estimate->omega_B = inputs.newest().omega_B;
    return;
  }
  estimate->p_WB = output.p_WB;
  estimate->v_WB = output.v_WB;
  estimate->q_WB = output.q_WB;
  estimate->omega_B = inputs.newest().omega_B - output.gyro_bias_B;
}

}  // namespace deltabench::estimator
