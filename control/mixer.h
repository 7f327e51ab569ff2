#pragma once

#include <Eigen/Core>

#include "control/vehicle_model.h"

namespace deltabench::control {

/// Which way each axis of the mixer's demand could not be met: `upper[a]` means the
/// achieved value on axis a is below the demand (more was asked than delivered, the demand
/// was positive-side saturated); `lower[a]` the opposite. Axes 0..2 are roll, pitch, yaw
/// torque about x_B, y_B, z_B. The rate controller freezes its integrator in the saturated
/// direction.
struct AxisSaturation {
  bool upper[3]{false, false, false};
  bool lower[3]{false, false, false};
  /// True if the collective had to be lowered (raised) to make room for the torques, or
  /// could not be met at all.
  bool thrust_upper{false};
  bool thrust_lower{false};

  [[nodiscard]] bool Any() const {
    return upper[0] || upper[1] || upper[2] || lower[0] || lower[1] || lower[2] || thrust_upper ||
           thrust_lower;
  }
};

/// What the mixer produced.
struct MixerResult {
  Eigen::Vector4d omega{Eigen::Vector4d::Zero()};   ///< rad/s, per rotor, in [ω_min, ω_max]
  bool saturated{false};                            ///< any demand not met exactly
  AxisSaturation saturation;                        ///< per axis and direction
  double thrust{0.0};                               ///< N, achieved collective along +z_B
  Eigen::Vector3d torque{Eigen::Vector3d::Zero()};  ///< N m, achieved body torque (B)
  double roll_pitch_scale{1.0};  ///< fraction of the roll/pitch demand delivered [0, 1]
  double yaw_scale{1.0};         ///< fraction of the yaw demand delivered [0, 1]
};

/// Mixer settings.
struct MixerConfig {
  /// If true the collective may also be *raised* to fit the roll/pitch differential (PX4's
  /// "airmode"); if false (PX4's default, MC_AIRMODE 0) the collective is only lowered and
  /// roll/pitch are scaled down when they do not fit at low thrust.
  bool airmode{false};
};

/// Control allocation for the X quadrotor (layout in vehicle_model.h).
///
/// Works on per-rotor thrusts T_i = k_f ω_i²: the 4x4 allocation matrix A maps T to
/// (collective, τ_x, τ_y, τ_z) and its inverse gives T from the demand. Saturation
/// handling (PX4's sequential desaturation): roll/pitch have priority — the collective is
/// shifted (down, or up in airmode) so the roll/pitch differential fits into
/// [T_min, T_max]; only if the differential alone exceeds the range are roll and pitch
/// scaled down together (direction kept). Yaw comes next: it is scaled down to what fits
/// beside roll/pitch, using a further collective shift. The collective is what gives.
class Mixer {
 public:
  /// Throws std::invalid_argument for non-positive k_f, arm_length, km_over_kf or an
  /// empty speed range.
  explicit Mixer(const VehicleModel& vehicle, const MixerConfig& config = {});

  /// thrust [N] along +z_B, torque [N m] in B -> rotor speeds.
  [[nodiscard]] MixerResult Mix(double thrust, const Eigen::Vector3d& torque) const;

  /// Collective and torques produced by rotor speeds [rad/s] (the forward map).
  [[nodiscard]] Eigen::Vector4d Wrench(const Eigen::Vector4d& omega) const;

  /// The allocation matrix A: (T, τ_x, τ_y, τ_z) = A · (T_0..T_3), T_i in N.
  [[nodiscard]] const Eigen::Matrix4d& allocation() const { return allocation_; }

 private:
  VehicleModel vehicle_;
  MixerConfig config_;
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d inverse_;
  double rotor_thrust_min_;
  double rotor_thrust_max_;
};

}  // namespace deltabench::control
