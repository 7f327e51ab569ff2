#pragma once

#include <Eigen/Core>
#include <cmath>

#include "kinematics/delta_kinematics.h"

namespace deltabench::control {

// The delta arm's kinematics (kinematics/), as the controllers name it.
using kinematics::DeltaGeometry;

/// The controller's *belief* of the vehicle (model.md §1, §2): what system identification
/// would have told the flight computer. It is deliberately separate from the physics'
/// truth (physics/vehicle_config.h); a mismatch between the two is part of robustness
/// testing. Rotor layout (X, shared with physics): rotor i at azimuth 45° + i·90° from x_B
/// at distance arm_length (0 front-left, 1 rear-left, 2 rear-right, 3 front-right), thrust
/// k_f ω_i² along +z_B, yaw moment s_i km_over_kf k_f ω_i² about +z_B, s = (+1, -1, +1, -1).
struct VehicleModel {
  /// kg, m_B: base + arm, no payload; the mass of every built-in outer loop (model.md §3-5)
  double mass{1.382};
  /// kg, believed payload mass: only the end-effector force f_end (ndob_hpf, ndob_hpf_plus)
  /// and ndob_hpf_plus's weight-moment term use it; changes of it move px4's hover thrust
  double payload_mass{0.0};
  Eigen::Vector3d inertia_diag{0.013, 0.013, 0.025};  ///< kg m^2, body frame B
  double arm_length{0.18};                            ///< m, centre to rotor
  double k_f{5.6e-6};                                 ///< N/(rad/s)^2
  double km_over_kf{0.016};                           ///< m, yaw moment per thrust
  double omega_min{0.0};                              ///< rad/s
  double omega_max{1100.0};                           ///< rad/s
  double motor_time_constant{0.025};                  ///< s, first-order lag on omega
  Eigen::Vector3d rotor_drag{0.5, 0.4, 0.0};          ///< 1/s, mass-normalised D (B)
  double gravity{9.81};                               ///< m/s^2, along -z_W
  DeltaGeometry arm_geometry;                         ///< believed delta-arm geometry
  Eigen::Vector3d arm_mount_B{0.0, 0.0, -0.04};       ///< m, arm base (frame A origin) in B

  /// Believed total mass [kg]: vehicle plus payload (not an outer-loop mass).
  [[nodiscard]] double TotalMass() const { return mass + payload_mass; }
  /// Largest thrust of one rotor [N] (k_f ω_max²).
  [[nodiscard]] double MaxRotorThrust() const { return k_f * omega_max * omega_max; }
  /// Largest collective thrust [N] (all four rotors at ω_max).
  [[nodiscard]] double MaxCollectiveThrust() const { return 4.0 * MaxRotorThrust(); }
  /// Roll (= pitch) torque authority [N m]: two rotors at ω_max, two at ω_min, lever
  /// arm_length·sin45°.
  [[nodiscard]] double MaxRollTorque() const {
    const double t_min = k_f * omega_min * omega_min;
    return 2.0 * (MaxRotorThrust() - t_min) * arm_length * std::sqrt(0.5);
  }
};

}  // namespace deltabench::control
