#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace deltabench::control {

/// Gains of PX4's tilt-priority quaternion attitude controller (MC_ROLL_P, MC_PITCH_P,
/// MC_YAW_P, MC_YAW_WEIGHT). Shared by the "px4" baseline and the reference controllers.
struct AttitudeGains {
  double roll_p{6.5};      ///< 1/s
  double pitch_p{6.5};     ///< 1/s
  double yaw_p{2.8};       ///< 1/s
  double yaw_weight{0.4};  ///< -, in (0, 1]: tilt priority
};

/// Tilts the unit vector `body_z` [W] toward +z_W so that its angle from z_W is at most
/// `max_angle` [rad]; the azimuth is kept (a vertical input is returned unchanged).
[[nodiscard]] Eigen::Vector3d LimitTilt(const Eigen::Vector3d& body_z, double max_angle);

/// Attitude (body -> world) with body z along the unit vector `body_z` [W] and heading
/// `yaw` [rad, from x_W]: x_B = normalize(y_C × z_B), y_C = (−sin ψ, cos ψ, 0), with the
/// nose kept forward when inverted.
[[nodiscard]] Eigen::Quaterniond BodyZToAttitude(const Eigen::Vector3d& body_z, double yaw);

/// The same rotation with a non-negative scalar part.
[[nodiscard]] Eigen::Quaterniond CanonicalQuaternion(const Eigen::Quaterniond& q);

/// PX4's tilt-priority quaternion P controller: the reduced attitude (shortest rotation of
/// the thrust axis) is corrected first, the yaw error is mixed in with weight yaw_weight,
/// and the body rates are gain · 2 vec(q_e) with q_e the rotation from the current
/// attitude q_WB to that mixed setpoint; the yaw gain is yaw_p / yaw_weight (PX4's yaw
/// gain compensation). Returns rad/s in B, without feed-forward and without rate limits.
[[nodiscard]] Eigen::Vector3d AttitudeRates(const Eigen::Quaterniond& q_WB,
                                            const Eigen::Quaterniond& q_sp,
                                            const AttitudeGains& gains);

}  // namespace deltabench::control
