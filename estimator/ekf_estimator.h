#pragma once

#include <cstdint>
#include <string>

#include "estimator/error_covariance.h"
#include "estimator/estimator_config.h"
#include "estimator/estimator_support.h"
#include "estimator/nav_state.h"
#include "estimator/state_estimator.h"

namespace deltabench::estimator {

/// Error-state (multiplicative) EKF on a delayed fusion horizon, in the manner of PX4's
/// EKF2. Nominal state: p_WB, v_WB, q_WB, gyro bias, accelerometer bias; 15-state error
/// covariance (ErrorCovariance). Gravity along -z_W.
///
/// Two states run at once:
///  - the delayed filter, at time t_d in the past: the mean and covariance given every
///    pose stamped up to t_d. It advances only through buffered IMU samples: to a pose's
///    stamp when the pose arrives (the pose is then fused at its stamp, exactly: the last
///    step ends on the IMU signal interpolated to the stamp), or, when no pose comes
///    (drop-out), in prediction_period steps that keep it at most fusion_horizon behind
///    the newest sample. Its mean steps at IMU rate; its covariance steps once per pose
///    interval (at most prediction_period long: about 100 Hz), on the state change over
///    the interval, which is EKF2's down-sampled prediction without its rounding of the
///    fusion time to the down-sampled IMU grid (at 1.5 m/s a 1 ms misalignment is 1.5 mm,
///    five times the pose noise).
///  - the output state at the newest IMU stamp. Between poses it takes one strapdown
///    step per IMU sample. After a fusion it is re-propagated: a copy of the delayed
///    posterior is run forward through the buffered samples to the newest stamp.
///
/// Why re-propagation and not EKF2's output predictor (a strapdown state at IMU rate
/// pulled toward the delayed filter by a complementary correction with its own time
/// constant): re-propagation makes the output exactly the filter's mean predicted to now,
/// with no correction time constant to tune, no lag after a large correction and no
/// output buffer to keep. Its cost is one strapdown step per buffered sample per pose:
/// latency x IMU rate steps (5 at 10 ms and 500 Hz, 25 at 50 ms) of about 45 ns each
/// (estimator/perf/estimator_perf.cc: OnPose takes ~1.2 us at 10 ms latency, ~2.1 us at
/// 50 ms, against ~0.06 us per OnImu), which keeps the estimator near 0.15 us per 1 kHz
/// tick at 10 ms and 0.23 us at 50 ms; the output predictor's advantage, a cost
/// independent of the latency, would matter at latencies of a few hundred milliseconds.
///
/// Estimate().covariance_diag is the delayed filter's, at t_d (the newest fused stamp):
/// it lags the estimate by the latency. DelayedEstimate() gives the delayed state itself.
///
/// Before the first pose the estimate is not valid (raw gyro rates, zero biases). The
/// first pose (once an IMU sample at or after its stamp arrived) initialises p and q
/// (v = 0, biases 0, covariance from the config); without attitude (has_attitude false or
/// fuse_attitude off) roll and pitch come from the accelerometer (vehicle at rest) and
/// yaw is 0 with a 1 rad std: the small-angle filter then needs the true yaw within a few
/// tenths of a radian of 0. A pose stamped before t_d, or not after the newest fused
/// stamp, is too late and is dropped; a pose stamped after
/// the newest IMU sample waits (one slot) for the IMU to reach its stamp. If the
/// covariance loses its positive diagonal or anything turns non-finite, the filter
/// restarts at the next pose. Nothing allocates after construction.
class EkfEstimator final : public StateEstimator {
 public:
  /// Counts of inputs the filter could not use, for tests and telemetry.
  struct Diagnostics {
    std::int64_t late_poses{0};       ///< stamped before the delayed filter's time
    std::int64_t replaced_poses{0};   ///< waiting poses overwritten by a newer one
    std::int64_t rejected_inputs{0};  ///< non-finite, or IMU stamps not increasing
    std::int64_t restarts{0};         ///< unhealthy covariance or state
    std::int64_t forced_advances{0};  ///< buffer full before the horizon was reached
  };

  /// Throws std::invalid_argument for a config that Validate rejects.
  explicit EkfEstimator(const EstimatorConfig& config);

  void Reset() override;
  void OnImu(const ImuInput& imu) override;
  void OnPose(const PoseInput& pose) override;
  [[nodiscard]] const StateEstimate& Estimate() const override { return estimate_; }
  [[nodiscard]] std::string name() const override { return "ekf"; }

  /// The delayed filter's posterior at its time t_d (stamp), with its covariance.
  [[nodiscard]] StateEstimate DelayedEstimate() const;
  /// The full error covariance of the delayed filter.
  [[nodiscard]] const ErrorCovariance::Matrix15& covariance() const { return P_.matrix(); }
  [[nodiscard]] const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  void ProcessPose(const PoseInput& pose);
  void Initialise(const PoseInput& pose);
  /// Mean and covariance of the delayed filter to `t` (<= the newest stamp).
  void AdvanceDelayed(double t);
  void Fuse(const PoseInput& pose);
  void Repropagate();
  /// The output state into estimate_ (at every input).
  void PublishEstimate();
  /// Biases and covariance into estimate_ (when the delayed filter moved).
  void PublishFilterState();
  void Restart();

  EstimatorConfig config_;
  ProcessNoise noise_;
  FilterInputs inputs_;
  bool initialised_{false};
  NavState delayed_;
  NavState output_;
  ErrorCovariance P_;
  double last_fused_stamp_{0.0};  // s, stamp of the newest pose fused (or initialised from)
  StateEstimate estimate_;
  Diagnostics diagnostics_;
};

}  // namespace deltabench::estimator
