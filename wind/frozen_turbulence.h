#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "wind/mean_wind.h"
#include "common/random_stream.h"
#include "wind/shaping_filter.h"
#include "wind/turbulence_parameters.h"
#include "wind/wind_config.h"
#include "wind/wind_field.h"

namespace deltabench::wind {

/// How a FrozenTurbulence maps time and place to its distance coordinate.
struct FrozenFieldOptions {
  ConvectionSpeed mode{ConvectionSpeed::kMean};
  double v_min{0.5};         ///< m/s, lower bound of V_eff (> 0)
  double history{10.0};      ///< m of field kept behind the newest sample (> 0)
  double physics_dt{0.001};  ///< s, the tick of Advance(); grid step = convection_speed * dt
};

/// Turbulence as a frozen field convected by the mean wind (Taylor's hypothesis).
///
/// The three components u (along the mean wind, MeanWindProfile::along_W), v (across it,
/// to its left) and w (up) are independent one-dimensional processes of a distance
/// coordinate xi [m], each a ShapingFilter on its own random sub-stream (Derive(0), (1),
/// (2) of the stream given). They are generated on a fixed grid xi_k = k * grid_step with
/// grid_step = convection_speed * physics_dt, lazily and strictly in order of k, starting
/// from the stationary distribution history metres before xi = 0; so the value at grid
/// point k is a pure function of (seed, config, physics_dt, k) whatever is queried (unless
/// the jump guard below fires). A ring buffer keeps the last `history` metres. Between grid
/// points the value is interpolated linearly, which lowers the variance there by about
/// grid_step / (2 L) (< 0.2 % for the default 1 ms tick, V <= 10 m/s, L >= 3 m); at the
/// grid points it is exact.
///
/// Where a point p_W [m] samples the field at time t [s]:
/// - ConvectionSpeed::kMean (default): xi = V (t - t0) - (p_W - p0) . u_hat, V =
///   convection_speed, u_hat = along_W, (t0, p0) = time and vehicle position of the first
///   Advance() (the world origin and t0 = 0 if VelocityAt comes first). A fixed point sees
///   a series that does not depend on the vehicle at all; a point d metres downstream of
///   another sees its series delayed by d / V; at the reference point the samples at the
///   physics ticks are exactly the grid samples (exact discretisation, no interpolation).
/// - ConvectionSpeed::kVehicle: Advance() accumulates s += V_eff dt with V_eff =
///   max(|U_mean(z_B) - v_WB|, v_min) and xi = s - (p_W - p_WB) . e_hat, e_hat the direction
///   of the air velocity relative to the vehicle (u_hat when it is ~0). The field in space is
///   the same for every trajectory, but the series met in time depends on the trajectory.
///
/// Limits: the field varies only along the convection direction (points displaced across
/// the wind or vertically see the same value: no lateral/vertical decorrelation);
/// sigma, L and V are evaluated at the fixed TurbulenceConfig::height, not at the vehicle's
/// height; points more than `history` m downstream of the newest sample see the oldest kept
/// sample; a forward jump of more than max(history, 50 L_max) (a diverging vehicle)
/// re-draws the state from the stationary distribution (correlation across it < e^-50).
class FrozenTurbulence : public WindField {
 public:
  /// `shapes` for (u, v, w); `params` from ResolveTurbulence (uses sigma, filter_length,
  /// convection_speed). Throws std::invalid_argument for non-positive options or if the
  /// ring buffer would exceed kMaxSamples.
  FrozenTurbulence(const std::array<RationalShape, 3>& shapes, const TurbulenceParameters& params,
                   const MeanWindProfile& mean, const FrozenFieldOptions& options,
                   const RandomStream& stream);

  Eigen::Vector3d VelocityAt(double t, const Eigen::Vector3d& p_W) override;
  void Advance(double t, const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB) override;

  /// (u, v, w) [m/s] in the mean-wind frame at distance coordinate xi [m] (generates
  /// forward as needed).
  Eigen::Vector3d ComponentsAt(double xi);
  /// The distance coordinate xi [m] where point p_W samples the field at time t.
  [[nodiscard]] double CoordinateOf(double t, const Eigen::Vector3d& p_W) const;

  [[nodiscard]] double grid_step() const { return grid_step_; }                ///< m
  [[nodiscard]] double convection_speed() const { return convection_speed_; }  ///< m/s
  /// Stationary variance [(m/s)^2] of channel 0 (u), 1 (v), 2 (w).
  [[nodiscard]] double variance(int channel) const;
  [[nodiscard]] const ShapingFilter& filter(int channel) const;

  /// Largest ring buffer, in samples.
  static constexpr std::int64_t kMaxSamples = std::int64_t{1} << 21;

 private:
  void GenerateUpTo(std::int64_t k);
  Eigen::Vector3d& Slot(std::int64_t k);
  [[nodiscard]] Eigen::Vector3d ToWorld(const Eigen::Vector3d& uvw) const;

  std::vector<ShapingFilter> filters_;
  std::vector<RandomStream> streams_;
  MeanWindProfile mean_;
  ConvectionSpeed mode_;
  double v_min_;
  double convection_speed_;
  double grid_step_;
  double jump_limit_;       // samples
  std::int64_t offset_;     // grid index of xi = 0
  std::int64_t capacity_;   // samples kept (the history)
  std::int64_t newest_{0};  // newest generated grid index
  std::vector<Eigen::Vector3d> ring_;  // a power of two >= capacity_ of samples
  std::size_t ring_mask_{0};

  bool anchored_{false};
  double t0_{0.0};
  Eigen::Vector3d p0_{Eigen::Vector3d::Zero()};
  // kVehicle state
  double s_{0.0};
  double t_prev_{0.0};
  Eigen::Vector3d p_ref_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d e_hat_;
};

}  // namespace deltabench::wind
