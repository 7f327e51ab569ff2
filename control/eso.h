#pragma once

#include <Eigen/Core>
#include <string>

namespace deltabench::control {

/// Parameters of the linear extended-state observer (model.md §5, the "eso" baseline).
struct EsoConfig {
  double bandwidth{10.0};  ///< rad/s, omega_0: all three observer poles at -omega_0
  double rate_hz{100.0};   ///< Hz, update rate (the outer loop)
  double b0{1.0};          ///< input gain: the control input u enters as b0 u [m/s^2]
};

/// Throws std::invalid_argument naming `<key>.<field>` unless bandwidth and rate_hz are
/// finite and > 0, b0 is finite and non-zero, and bandwidth < pi rate_hz (omega_0 T < pi:
/// a bandwidth beyond the Nyquist rate cannot be resolved by the sampling; the discrete
/// observer itself is stable for any omega_0 T > 0, see Eso).
void ValidateEsoConfig(const EsoConfig& config, const std::string& key = "eso");

/// Linear extended-state observer, one independent copy per world axis (same gains):
/// states position p, velocity v and total disturbance acceleration d of
///
///   p_dot = v,  v_dot = b0 u + d,  d_dot = 0.
///
/// Continuous design: gains (3 w0, 3 w0^2, w0^3) put the error poles at (s + w0)^3.
/// Discretisation (documented choice): the plant is discretised *exactly* by zero-order
/// hold at T = 1/rate_hz (exact for a command held over the interval and a constant d):
///
///   Phi = [1 T T^2/2; 0 1 T; 0 0 1],  Gamma = [T^2/2; T; 0] b0,
///
/// and the observer is the current-estimate form (the sample at k corrects the estimate at
/// k, no one-sample delay):
///
///   predict  x- = Phi x+[k-1] + Gamma u[k-1],   correct  x+[k] = x- + L (y[k] - x-_p).
///
/// L is placed so the error dynamics (I - L C) Phi have the triple pole e^{-w0 T}, the exact
/// image z = e^{sT} of the continuous poles, so the bandwidth is w0 at any rate, and the
/// observer is stable for every w0 T > 0 (|e^{-w0 T}| < 1). As w0 T -> 0,
/// L / T -> (3 w0, 3 w0^2, w0^3), the continuous gains. (Forward Euler of the continuous
/// observer would instead need w0 T < 2 and shift the poles to 1 - w0 T.)
class Eso {
 public:
  /// Throws std::invalid_argument as ValidateEsoConfig. Starts at Reset(0).
  explicit Eso(const EsoConfig& config);

  /// Estimates set to p [m], v [m/s], d [m/s^2] (world), as if just corrected.
  void Reset(const Eigen::Vector3d& p = Eigen::Vector3d::Zero(),
             const Eigen::Vector3d& v = Eigen::Vector3d::Zero(),
             const Eigen::Vector3d& d = Eigen::Vector3d::Zero());

  /// One sample: measured position y [m, world] (mocap) and the control input u held over
  /// the interval that ends at this sample (the previous tick's command, zero after a
  /// reset; the observer adds b0 u [m/s^2]).
  void Update(const Eigen::Vector3d& p_measured, const Eigen::Vector3d& u_applied);

  [[nodiscard]] const Eigen::Vector3d& position() const { return p_; }     ///< m, W
  [[nodiscard]] const Eigen::Vector3d& velocity() const { return v_; }     ///< m/s, W
  [[nodiscard]] const Eigen::Vector3d& disturbance() const { return d_; }  ///< m/s^2, W
  /// Discrete correction gains (L_p, L_v, L_d) [1, 1/s, 1/s^2], the same for every axis.
  [[nodiscard]] const Eigen::Vector3d& gains() const { return gains_; }
  /// Error-dynamics matrix (I - L C) Phi of one axis; its eigenvalues are e^{-w0 T}.
  [[nodiscard]] Eigen::Matrix3d ErrorDynamics() const;
  [[nodiscard]] const EsoConfig& config() const { return config_; }

 private:
  EsoConfig config_;
  double dt_;
  Eigen::Matrix3d phi_;
  Eigen::Vector3d gamma_;
  Eigen::Vector3d gains_;
  Eigen::Vector3d p_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d d_{Eigen::Vector3d::Zero()};
};

}  // namespace deltabench::control
