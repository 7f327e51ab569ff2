#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace deltabench::estimator {

// The state estimator between the sensors and the controller under test: it fuses the
// IMU (body frame B, FLU) with the delayed motion-capture pose (world frame W, ENU) into
// an estimate of the base state at the newest IMU stamp. Frames and units follow
// control/controller.h; gravity acts along -z_W.

/// One IMU sample: a point sample of the specific force and body rates at `stamp`.
struct ImuInput {
  double stamp{0.0};  ///< s, time of the sample
  /// m/s^2, R_WB^T (a_WB + g z_W) plus bias and noise, frame B
  Eigen::Vector3d specific_force_B{0.0, 0.0, 9.81};
  Eigen::Vector3d omega_B{Eigen::Vector3d::Zero()};  ///< rad/s, body rates plus bias and noise
};

/// One motion-capture pose. It is handed to the estimator when it arrives, after the
/// system's latency; `stamp` is the time at which the pose was true (the exposure time).
struct PoseInput {
  double stamp{0.0};                                        ///< s, exposure time
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m, base position in W
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body -> world
  bool has_attitude{true};  ///< false: q_WB carries nothing (position-only tracker)
  /// m/s, world: the motion-capture system's own velocity, where it streams one. Only the
  /// `raw` estimator reads it (to pass it through unchanged); the filters ignore it.
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};
  bool has_velocity{false};  ///< whether v_WB is set
};

/// What an estimator knows of the base.
struct StateEstimate {
  /// s, the time at which p_WB, v_WB, q_WB hold: the newest IMU stamp for the filters,
  /// the stamp of the newest pose for `raw`; -1 before anything arrived.
  double stamp{-1.0};
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m, world
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};            ///< m/s, world
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body -> world
  /// rad/s, body rates of the newest IMU sample with the gyro bias estimate removed, B
  Eigen::Vector3d omega_B{Eigen::Vector3d::Zero()};
  Eigen::Vector3d accel_bias_B{Eigen::Vector3d::Zero()};  ///< m/s^2, estimated, B
  Eigen::Vector3d gyro_bias_B{Eigen::Vector3d::Zero()};   ///< rad/s, estimated, B
  /// Variances of position [m^2, W], velocity [(m/s)^2, W], attitude error [rad^2, B],
  /// gyro bias [(rad/s)^2] and accelerometer bias [(m/s^2)^2], in that order. Estimators
  /// that keep no covariance leave zeros (see each estimator for the time it refers to).
  Eigen::Matrix<double, 15, 1> covariance_diag{Eigen::Matrix<double, 15, 1>::Zero()};
  /// false until the first pose arrived (or after the filter restarted): until then
  /// p, v, q are not estimated and omega_B is the raw gyro.
  bool valid{false};
};

/// A known state to start from: the base at rest in steady flight (a trimmed start), as a
/// flight computer that has been flying there for a while would have estimated it.
struct StartState {
  double stamp{0.0};                                        ///< s, when it holds
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m, world
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};            ///< m/s, world
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body -> world
  Eigen::Vector3d gyro_bias_B{Eigen::Vector3d::Zero()};     ///< rad/s, B
  Eigen::Vector3d accel_bias_B{Eigen::Vector3d::Zero()};    ///< m/s^2, B
};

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
