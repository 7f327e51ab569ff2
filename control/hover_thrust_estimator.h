#pragma once

#include <string>

#include "common/param_spec.h"

namespace deltabench::control {

/// Parameters of the hover-thrust estimator (PX4's mc_hover_thrust_estimator, HTE_*
/// parameters, PX4's defaults and units). Thrust is *normalised*: 1 is the largest
/// collective thrust (four rotors at ω_max), as PX4's thrust setpoints.
struct HoverThrustEstimatorConfig {
  double process_noise{0.0036};  ///< normalised thrust / s, HTE_HT_NOISE (1σ), [1e-4, 1]
  double acc_gate{3.0};          ///< SD, HTE_ACC_GATE, innovation gate, [1, 10]
  double initial_error{0.1};     ///< normalised thrust, HTE_HT_ERR_INIT (1σ), [0, 1]
  /// normalised thrust, HTE_THR_RANGE: the estimate stays within ± this of the initial
  /// hover thrust (PX4: of MPC_THR_HOVER), [0.01, 0.4]
  double thrust_range{0.2};
  /// m/s, HTE_VXY_THR: above this horizontal speed the measurement noise grows linearly
  double vxy_threshold{10.0};
  /// m/s, HTE_VZ_THR: above this vertical speed the measurement noise grows linearly
  double vz_threshold{2.0};
};

/// The estimator's keys (px4.hte.*), each with its unit, range and help.
const params::SpecList<HoverThrustEstimatorConfig>& HoverThrustEstimatorSpecs();

/// Throws std::invalid_argument naming the key unless every field lies in its key's range.
void ValidateHoverThrustEstimatorConfig(const HoverThrustEstimatorConfig& config);

/// One-state Kalman filter of the hover thrust h (the normalised thrust that holds
/// altitude), after PX4's zero-order hover-thrust EKF. Written from its equations:
///
///   state      h[k+1] = h[k] + w,   w ~ N(0, (σ_q dt)²)               (a random walk)
///   measure    a_z = g (T_z / h − 1) + v,   v ~ N(0, R)
///
/// with a_z the measured vertical acceleration [m/s², up] and T_z the vertical component of
/// the thrust the motors were commanded (normalised). The measurement is linearised at the
/// estimate, H = ∂a_z/∂h = −g T_z / h². Each sample: the innovation ν = a_z − g (T_z/h − 1)
/// with variance S = H² P + s² R is gated (ν² < γ² S, γ = acc_gate); a passing sample
/// updates h += K ν, P = (1 − K H) P, K = P H / S (h kept in [h₀ − range, h₀ + range] and
/// [0.1, 0.9]). R is learned from the residuals: R ← (1 − α) R + α ((r − r̄)² + H² P),
/// α = dt / (2 s + dt), r̄ the residual low-passed at 1 s, R in [1, 400] (m/s²)²; s ≥ 1 is
/// the speed scaling of the noise (above vxy/vz_threshold). When samples keep failing the
/// gate (the low-passed signed test ratio beyond 0.2, e.g. after a payload is picked up)
/// P is raised by 1000 σ_q² dt to re-converge. The estimate is *valid* once P < 0.001 has
/// held for 2 s; a position controller uses it only then.
class HoverThrustEstimator {
 public:
  /// `hover_thrust` h₀ in (0, 1): the initial estimate (PX4's MPC_THR_HOVER) and the centre
  /// of the allowed range; `gravity` g [m/s²] of the measurement model. Throws
  /// std::invalid_argument for a bad config, h₀ or g.
  HoverThrustEstimator(const HoverThrustEstimatorConfig& config, double hover_thrust,
                       double gravity);

  /// Back to h₀ with variance initial_error², R = 5 (m/s²)², not valid.
  void Reset();
  /// Starts converged at `hover_thrust` (clamped into the range): P at its steady state for
  /// the current R and a sample period `dt`, valid at once (a vehicle that has been
  /// hovering there).
  void ResetConverged(double hover_thrust, double dt);

  /// Moves the estimate to `hover_thrust` (clamped into the range), keeping the variance and
  /// the validity: the flight computer was told the hover thrust changed (a payload belief).
  void SetEstimate(double hover_thrust);

  /// One sample: measured vertical acceleration [m/s², up, world], vertical thrust T_z
  /// (normalised), horizontal and vertical speed [m/s] (noise scaling), dt [s] since the
  /// last sample (> 0; a non-positive dt skips the sample).
  void Update(double acc_z, double thrust_z, double speed_xy, double speed_z, double dt);

  [[nodiscard]] double hover_thrust() const { return h_; }  ///< normalised
  [[nodiscard]] double variance() const { return p_; }      ///< normalised thrust²
  [[nodiscard]] double measurement_variance() const { return r_; }  ///< (m/s²)²
  [[nodiscard]] double innovation() const { return innovation_; }   ///< m/s²
  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] double min_hover_thrust() const { return h_min_; }
  [[nodiscard]] double max_hover_thrust() const { return h_max_; }
  [[nodiscard]] const HoverThrustEstimatorConfig& config() const { return config_; }

 private:
  HoverThrustEstimatorConfig config_;
  double h0_;
  double g_;
  double h_min_;
  double h_max_;
  double h_{0.5};
  double p_{0.01};
  double r_{5.0};
  double residual_lpf_{0.0};
  double ratio_lpf_{0.0};
  double innovation_{0.0};
  double valid_time_{0.0};
  bool valid_{false};
};

}  // namespace deltabench::control
