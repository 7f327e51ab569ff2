#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace deltabench::messages {

// What a state estimator (estimator/state_estimator.h) gives: the base state at the newest
// IMU stamp. Frames and units as in messages/observation.h.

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

}  // namespace deltabench::messages
