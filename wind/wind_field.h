#pragma once

#include <Eigen/Core>
#include <cstddef>

namespace deltabench::wind {

/// The air velocity field the vehicle flies through.
///
/// One interface for every model (constant, mean + shear, turbulence, gusts and their
/// sums). Implementations are stateful (turbulence filters step forward in time), so a
/// field belongs to exactly one episode. Queries must come in non-decreasing `t`.
class WindField {
 public:
  virtual ~WindField() = default;

  /// Wind velocity [m/s] in the world frame W (ENU) at time `t` [s] and world point
  /// `p_W` [m].
  virtual Eigen::Vector3d VelocityAt(double t, const Eigen::Vector3d& p_W) = 0;

  /// Adds the wind velocity at each of the `n` points `p_W[k]` to `w_W[k]` (time `t`): the
  /// same values as `VelocityAt`, in one call for the many points of one tick (the physics
  /// samples every body). Fields override it where that saves work (the composite passes the
  /// whole query to each component; gusts, uniform in space, are evaluated once).
  virtual void AddVelocitiesAt(double t, const Eigen::Vector3d* p_W, Eigen::Vector3d* w_W,
                               std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) w_W[k] += VelocityAt(t, p_W[k]);
  }

  /// Tells the field where the vehicle is and how fast it moves, once per physics tick,
  /// before any `VelocityAt(t, ...)` of that tick: `t` [s], vehicle reference point `p_WB`
  /// [m] and its velocity `v_WB` [m/s], world frame. Frozen-field turbulence anchors itself
  /// at the first call (default mode) or advances with the vehicle's motion relative to the
  /// mean wind (v_eff = vehicle mode, see wind/frozen_turbulence.h); static fields ignore it.
  virtual void Advance(double t, const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB) {
    (void)t;
    (void)p_WB;
    (void)v_WB;
  }
};

/// A uniform wind, constant in time and space.
class ConstantWind final : public WindField {
 public:
  explicit ConstantWind(const Eigen::Vector3d& w_W = Eigen::Vector3d::Zero()) : w_W_(w_W) {}
  Eigen::Vector3d VelocityAt(double /*t*/, const Eigen::Vector3d& /*p_W*/) override { return w_W_; }
  void set_velocity(const Eigen::Vector3d& w_W) { w_W_ = w_W; }

 private:
  Eigen::Vector3d w_W_;
};

}  // namespace deltabench::wind
