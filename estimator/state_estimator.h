#pragma once

#include <string>

#include "messages/estimator_inputs.h"
#include "messages/state_estimate.h"

namespace deltabench::estimator {

// The state estimator between the sensors and the controller under test: it fuses the
// IMU (body frame B, FLU) with the delayed motion-capture pose (world frame W, ENU) into
// an estimate of the base state at the newest IMU stamp. Frames and units follow
// messages/observation.h; gravity acts along -z_W.

// The messages the estimator takes and gives (messages/).
using messages::ImuInput;
using messages::PoseInput;
using messages::StartState;
using messages::StateEstimate;

/// A state estimator. Inputs come in time order per stream (IMU stamps strictly
/// increasing; pose stamps increasing); poses arrive after their stamp. No member throws
/// for finite inputs; non-finite inputs are ignored.
class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  /// Back to the state right after construction.
  virtual void Reset() = 0;
  /// A new IMU sample (called when it arrives, which is at its stamp).
  virtual void OnImu(const ImuInput& imu) = 0;
  /// A motion-capture pose, when it arrives (its stamp is in the past by the latency).
  virtual void OnPose(const PoseInput& pose) = 0;
  /// The current estimate (predicted to the newest IMU stamp by the filters).
  [[nodiscard]] virtual const StateEstimate& Estimate() const = 0;
  /// Short name ("ekf", "complementary", "raw").
  [[nodiscard]] virtual std::string name() const = 0;
  /// Starts the filter at `start` instead of at the first pose: called once, after the IMU
  /// sample stamped start.stamp arrived and before any pose. The estimate is valid at once
  /// (predicted to the newest IMU sample); poses stamped at or after start.stamp are then
  /// fused as usual. The filters keep their configured initial covariance. Returns false
  /// (and changes nothing) when the estimator cannot: no IMU sample yet, or a non-finite
  /// state.
  virtual bool Start(const StartState& start) = 0;
};

}  // namespace deltabench::estimator
