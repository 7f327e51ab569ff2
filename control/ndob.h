#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "control/butterworth.h"

namespace deltabench::control {

/// Parameters of the nonlinear disturbance observer (model.md §4).
struct NdobConfig {
  double gain{7.0};        ///< kg/s, c: the observer bandwidth is c / mass [rad/s]
  double mass{1.382};      ///< kg, the controller's *belief* of the total mass
  double cutoff_hz{50.0};  ///< Hz, output Butterworth low-pass (the study's 50 Hz)
  double rate_hz{500.0};   ///< Hz, update rate: the IMU rate (400 or 500 Hz)
  double gravity{9.81};    ///< m/s^2, along -z_W
};

/// Throws std::invalid_argument naming `<key>.<field>` unless: gain, mass and rate_hz are
/// finite and > 0; gravity is finite and >= 0; 0 < cutoff_hz < rate_hz / 2 (Nyquist: 50 Hz
/// needs an IMU faster than 100 Hz); and (gain / mass) / rate_hz < 2, the stability bound
/// of the discrete update (see Ndob).
void ValidateNdobConfig(const NdobConfig& config, const std::string& key = "ndob");

/// Nonlinear disturbance observer of the translational dynamics m p_ddot = T z_B - m g z_W + f
/// (world W, ENU), run once per IMU sample:
///
///   f_raw[k+1] = f_raw[k] + lambda (m a_W - T z_B + m g z_W - f_raw[k]),  lambda = (c/m) dt
///
/// with a_W the measured acceleration in the world (see WorldAcceleration), T the collective
/// thrust the controller believes it applied and m the believed mass. The error obeys
/// e[k+1] = (1 - lambda) e[k]: stable for 0 < lambda < 2, monotone for lambda <= 1, and for
/// small lambda the continuous first-order lag of time constant m / c. The output estimate
/// is f_raw smoothed by a second-order Butterworth low-pass (cutoff_hz at rate_hz).
///
/// What it estimates: every force the model leaves out. With a true mass m_t the steady
/// state is f_hat = f - (m_t - m)(a_W + g z_W): a mass belief error appears as a force.
class Ndob {
 public:
  /// Throws std::invalid_argument as ValidateNdobConfig. Starts at Reset(0).
  explicit Ndob(const NdobConfig& config);

  /// Sets the raw and the filtered estimate to f0 [N, world] (filter at steady state).
  void Reset(const Eigen::Vector3d& f0 = Eigen::Vector3d::Zero());

  /// One IMU sample: specific force [m/s^2, body B] (a - g, as an accelerometer reads),
  /// attitude q_WB (body -> world; normalised here) and believed collective thrust [N,
  /// along +z_B]. Returns the filtered estimate [N, world].
  const Eigen::Vector3d& Update(const Eigen::Vector3d& specific_force_B,
                                const Eigen::Quaterniond& q_WB, double thrust);

  /// Measured acceleration in the world [m/s^2]: the accelerometer reads
  /// f_B = R_WB^T (a_W + g z_W), so a_W = R_WB f_B - g z_W.
  [[nodiscard]] static Eigen::Vector3d WorldAcceleration(const Eigen::Vector3d& specific_force_B,
                                                         const Eigen::Matrix3d& R_WB,
                                                         double gravity);

  [[nodiscard]] const Eigen::Vector3d& estimate() const { return filter_.output(); }  ///< N, W
  /// Unfiltered observer state [N, world].
  [[nodiscard]] const Eigen::Vector3d& raw() const { return raw_; }
  /// Last residual m a_W - T z_B + m g z_W [N, world], the force the sample explains.
  [[nodiscard]] const Eigen::Vector3d& residual() const { return residual_; }
  [[nodiscard]] const NdobConfig& config() const { return config_; }
  /// lambda = (c/m) dt, the discrete update factor.
  [[nodiscard]] double update_factor() const { return lambda_; }

 private:
  NdobConfig config_;
  double lambda_;
  Butterworth2<Eigen::Vector3d> filter_;
  Eigen::Vector3d raw_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d residual_{Eigen::Vector3d::Zero()};
};

}  // namespace deltabench::control
