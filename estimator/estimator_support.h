#pragma once

#include <cstddef>

#include "estimator/estimator_config.h"
#include "estimator/imu_history.h"
#include "estimator/nav_state.h"
#include "estimator/state_estimator.h"

namespace deltabench::estimator {

// What the delayed-horizon filters (EkfEstimator, ComplementaryEstimator) share: the size
// of their IMU buffer, the input checks, the inputs they hold between calls and the
// published output state.

/// Validates `config` (throws std::invalid_argument as Validate does) and returns the IMU
/// buffer size [samples] of a filter that lags the newest sample by up to fusion_horizon
/// [s]: the samples within the horizon, plus the one that triggers an advance, plus slack
/// for an IMU clock a little faster than imu_rate_hz [Hz].
[[nodiscard]] std::size_t HistoryCapacity(const EstimatorConfig& config);

/// Whether the stamp [s], the specific force [m/s^2] and the rates [rad/s] are finite.
[[nodiscard]] bool Finite(const ImuInput& imu);
/// Whether the stamp [s], the position [m] and, where the pose has one, the attitude are
/// finite.
[[nodiscard]] bool Finite(const PoseInput& pose);
/// Whether position [m], velocity [m/s], attitude and biases are finite.
[[nodiscard]] bool Finite(const NavState& state);

/// The inputs a delayed-horizon filter holds between calls: the IMU samples its delayed
/// state has not consumed yet, the newest sample, and one pose that waits for the IMU to
/// reach its stamp. Allocates only at construction.
class FilterInputs {
 public:
  /// Validates `config` and sizes the buffer (HistoryCapacity); throws as Validate does.
  explicit FilterInputs(const EstimatorConfig& config);

  /// Back to the state after construction: no samples, no waiting pose.
  void Clear();

  /// Whether `imu` can be used: finite and stamped after the newest sample [s].
  [[nodiscard]] bool Accepts(const ImuInput& imu) const;
  /// Makes `imu` the newest sample, first dropping the oldest where the buffer is full (a
  /// filter that still needs it consumes it before). Requires Accepts(imu).
  void Push(const ImuInput& imu);

  /// Whether `pose` has to wait: no IMU sample yet, or stamped after the newest one [s].
  /// A pose that waits is kept, in place of any pose that waited before.
  [[nodiscard]] bool Defer(const PoseInput& pose);
  /// Whether a pose is waiting.
  [[nodiscard]] bool pose_waiting() const { return pose_waiting_; }
  /// Once the newest sample reached the stamp of the waiting pose: that pose, which no
  /// longer waits (the pointer holds until the next Defer or Clear); otherwise nullptr.
  [[nodiscard]] const PoseInput* TakeDuePose();

  /// The nominal state at the first pose: at its stamp [s] and position [m], on the IMU
  /// signal at that stamp, velocity and biases zero, attitude identity (the caller sets
  /// it, then the world acceleration). The buffer drops the samples stamped up to the pose
  /// (ImuHistory::DropThrough); with none buffered the newest sample is held.
  [[nodiscard]] NavState StateAtFirstPose(const PoseInput& pose);

  [[nodiscard]] ImuHistory& history() { return history_; }
  [[nodiscard]] const ImuHistory& history() const { return history_; }
  /// The newest sample (a default ImuInput before the first).
  [[nodiscard]] const ImuInput& newest() const { return newest_; }
  [[nodiscard]] bool has_imu() const { return has_imu_; }

 private:
  ImuHistory history_;
  ImuInput newest_;
  bool has_imu_{false};
  PoseInput waiting_pose_;
  bool pose_waiting_{false};
};

/// Writes the output state (at the newest IMU stamp) into `estimate`: stamp [s] (-1 before
/// any IMU sample), p [m], v [m/s], q and the bias-corrected rates [rad/s] of the newest
/// sample, valid = initialised. Before initialisation only the raw rates are written.
/// Biases and covariance are left to the caller.
void PublishOutput(const NavState& output, const FilterInputs& inputs, bool initialised,
                   StateEstimate* estimate);

}  // namespace deltabench::estimator
