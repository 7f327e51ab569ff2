#pragma once

// Helpers shared by the wind field tests (wind_field_test.cc, wind_models_test.cc).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "wind/wind_config.h"
#include "wind/wind_factory.h"

namespace deltabench::wind::test {

/// A mean wind of `speed` [m/s] toward 30° (no shear) with turbulence given directly:
/// sigma (1, 0.8, 0.6) m/s, length scales (20, 20, 3) m; the rest as WindConfig has it.
inline WindConfig DirectTurbulenceToward30Deg(double speed) {
  WindConfig c;
  c.mean.speed = speed;
  c.mean.direction_deg = 30.0;
  c.turbulence.intensity = TurbulenceIntensity::kDirect;
  c.turbulence.sigma = Eigen::Vector3d(1.0, 0.8, 0.6);
  c.turbulence.length = Eigen::Vector3d(20.0, 20.0, 3.0);
  return c;
}

/// Whether two series of wind vectors [m/s] hold the same values bit for bit.
inline bool SameBytes(const std::vector<Eigen::Vector3d>& a,
                      const std::vector<Eigen::Vector3d>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(a[i].data(), b[i].data(), 3 * sizeof(double)) != 0) return false;
  }
  return true;
}

/// Two fields of `config` with the same seed, advanced along a probe's path for `ticks`
/// ticks of dt [s] (p_WB(t) [m] and v_WB(t) [m/s], world): at each tick one is asked point
/// by point (VelocityAt), the other at once (AddVelocitiesAt), for the wind at the probe
/// plus each of `offsets` [m]. Asserts that they agree bit for bit and, where `worst` is
/// given, sets it to the largest difference of a component [m/s] met (0 when they agree).
template <typename Position, typename Velocity>
void ExpectManyPointQueryMatches(const WindConfig& config, double dt, std::uint64_t seed, int ticks,
                                 Position p_WB_at, Velocity v_WB_at,
                                 const std::vector<Eigen::Vector3d>& offsets,
                                 double* worst = nullptr) {
  auto one = MakeWindField(config, dt, seed);
  auto many = MakeWindField(config, dt, seed);
  std::vector<Eigen::Vector3d> points(offsets.size());
  double largest = 0.0;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d p_WB = p_WB_at(t);
    const Eigen::Vector3d v_WB = v_WB_at(t);
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = p_WB + offsets[i];
    one->Advance(t, p_WB, v_WB);
    many->Advance(t, p_WB, v_WB);
    std::vector<Eigen::Vector3d> at(points.size(), Eigen::Vector3d::Zero());
    many->AddVelocitiesAt(t, points.data(), at.data(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d w = one->VelocityAt(t, points[i]);
      largest = std::max(largest, (w - at[i]).cwiseAbs().maxCoeff());
      ASSERT_EQ(std::memcmp(w.data(), at[i].data(), 3 * sizeof(double)), 0)
          << "point " << i << " at t = " << t;
    }
  }
  if (worst != nullptr) *worst = largest;
}

}  // namespace deltabench::wind::test
