#pragma once

#include <string>

#include "estimator/state_estimator.h"

namespace deltabench::estimator {

/// No estimation: today's behaviour. The estimate is the newest pose as it arrived
/// (p_WB, q_WB unchanged, stamp = the pose's stamp; a pose without attitude leaves the
/// previous q_WB, identity at first), its velocity the pose's own v_WB
/// when it has one (has_velocity: the motion-capture system's differenced, optionally
/// filtered velocity, passed through bit for bit), else the backward difference of the
/// last two pose positions over their stamps (0 for the first pose); omega_B is the
/// newest gyro sample unchanged. Biases and covariance stay zero. Valid from the first
/// pose on.
class RawEstimator final : public StateEstimator {
 public:
  RawEstimator() = default;

  void Reset() override;
  void OnImu(const ImuInput& imu) override;
  void OnPose(const PoseInput& pose) override;
  [[nodiscard]] const StateEstimate& Estimate() const override { return estimate_; }
  [[nodiscard]] std::string name() const override { return "raw"; }
  /// As a pose at start.stamp with the start's velocity (biases stay zero: raw keeps none).
  bool Start(const StartState& start) override;

 private:
  StateEstimate estimate_;
  bool have_pose_{false};
};

}  // namespace deltabench::estimator
