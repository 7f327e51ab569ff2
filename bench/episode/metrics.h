#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "bench/episode/running_stats.h"

namespace deltabench::bench {

/// How an episode ended.
enum class EpisodeStatus {
  kOk,                ///< ran its full duration
  kNonFinite,         ///< the state or a command became NaN / infinite
  kFlipped,           ///< tilt past episode.max_tilt
  kGroundContact,     ///< the vehicle touched the ground
  kPositionBound,     ///< base error past episode.max_position_error
  kSpeedBound,        ///< base speed past episode.max_speed
  kServoSingularity,  ///< the linkage reached a singular configuration
  kControllerError,   ///< the controller threw or failed
};

/// "ok", "non_finite", "flipped", ... (stable names used in every output file).
std::string StatusName(EpisodeStatus status);

/// Per-episode metrics, from ground truth after episode.settle_time. An episode that ends
/// before its settle time has no tick in that window: its windowed metrics (all but
/// closure_error_max and duration) are NaN (empty cells in episodes.csv, null in JSON).
struct EpisodeMetrics {
  double base_rmse{0.0};        ///< m, RMS of |p_WB - p_ref|
  double base_max_error{0.0};   ///< m, max of |p_WB - p_ref|
  /// m, RMS of |p_WE - p_WE,des| in W; for an arm-frame reference p_WE,des is that reference
  /// placed at the actual base pose (the arm's tracking error), for a world-frame reference
  /// it is the reference itself (the error the base's motion adds included)
  double ee_rmse{0.0};
  double ee_std{0.0};           ///< m, standard deviation of |p_WE - p_WE,des|
  double ee_max_error{0.0};     ///< m
  double max_tilt{0.0};         ///< rad, largest base tilt
  double motor_saturation_time{0.0};  ///< s, time the mixer could not meet the demand
  double servo_saturation_time{0.0};  ///< s, time a servo command was at its velocity limit
  double closure_error_max{0.0};      ///< m, largest ball-joint gap of the linkage
  /// m, RMS of |p_WB,est - p_WB|: the flight computer's state estimate at each controller
  /// step against the truth at that time (from the estimate's start)
  double estimate_position_rmse{0.0};
  double estimate_velocity_rmse{0.0};  ///< m/s, RMS of |v_WB,est - v_WB|
  double estimate_attitude_rmse{0.0};  ///< rad, RMS of the angle between q_WB,est and q_WB
  double duration{0.0};               ///< s, simulated time until the end
};

/// Names and values of the metrics, in a fixed order (for tables and CSV columns).
std::vector<std::pair<std::string, double>> MetricList(const EpisodeMetrics& metrics);

/// Unit of a metric of MetricList ("m", "rad", "s"; "" when unknown).
std::string MetricUnit(const std::string& metric);
/// What a metric of MetricList is, for tables and plots ("base position RMSE"); the name
/// itself when unknown.
std::string MetricLabel(const std::string& metric);

/// One physics tick as the metrics see it (ground truth).
struct MetricSample {
  double t{0.0};                                       ///< s
  Eigen::Vector3d base_error{Eigen::Vector3d::Zero()};  ///< m, p_WB - base reference at t
  Eigen::Vector3d ee_error{Eigen::Vector3d::Zero()};    ///< m, p_WE - p_WE,des
  double tilt{0.0};                                    ///< rad
  bool motor_saturated{false};
  double servo_command_max{0.0};  ///< rad/s, largest |servo velocity command|
  double closure_error{0.0};      ///< m
};

/// Accumulates EpisodeMetrics over the ticks of an episode in O(1) memory: the errors from
/// episode.settle_time on, the loop-closure error and the duration over every tick.
class MetricsRecorder {
 public:
  /// `dt` [s] the physics step, `servo_limit` [rad/s] the servo velocity limit, `arm`
  /// whether there is an arm (no end-effector metrics without).
  MetricsRecorder(double settle_time, double dt, double servo_limit, bool arm);

  /// Whether a sample at time t [s] counts toward the errors (t >= settle_time).
  [[nodiscard]] bool Counts(double t) const { return t >= settle_time_ - 1e-12; }
  void Add(const MetricSample& sample);
  /// The state estimate a controller step flew on at time t [s], against the truth then:
  /// position [m] and velocity [m/s] errors (estimate - truth), attitude error [rad].
  void AddEstimate(double t, const Eigen::Vector3d& position_error,
                   const Eigen::Vector3d& velocity_error, double attitude_error);
  [[nodiscard]] EpisodeMetrics Finish() const;

 private:
  double settle_time_;
  double dt_;
  double servo_limit_;
  bool arm_;
  RunningStats base_err_;
  RunningStats ee_err_;
  RunningStats est_p_err_;
  RunningStats est_v_err_;
  RunningStats est_att_err_;
  EpisodeMetrics m_;
};

}  // namespace deltabench::bench
