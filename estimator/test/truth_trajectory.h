#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <utility>
#include <vector>

namespace deltabench::estimator::test {

/// One term A sin(w t + phi) of a sum of sines.
struct Sine {
  double amplitude{0.0};  ///< in the unit of the signal
  double omega{0.0};      ///< rad/s
  double phase{0.0};      ///< rad
};

/// A smooth 3-D motion: each position axis and each ZYX Euler angle (roll, pitch, yaw) is
/// an offset plus a sum of sines, so p, v, a, q and omega_B are known in closed form.
struct TrajectoryShape {
  Eigen::Vector3d position_offset{Eigen::Vector3d::Zero()};  ///< m
  std::array<std::vector<Sine>, 3> position;                 ///< m, x y z in W
  Eigen::Vector3d euler_offset{Eigen::Vector3d::Zero()};     ///< rad, roll pitch yaw
  std::array<std::vector<Sine>, 3> euler;                    ///< rad
  double yaw_rate{0.0};  ///< rad/s, a constant yaw rate added to the yaw

  /// A 3-D figure at 1.5 m/s RMS speed (peaks near 2.3 m/s), accelerations to 3 m/s^2,
  /// roll and pitch to +-0.25 rad, a turning yaw.
  static TrajectoryShape Moving();
  /// Hover at 1 m with a fixed, slightly tilted attitude.
  static TrajectoryShape Static();
};

/// The truth at one instant. Frames: W world ENU, B body FLU; gravity along -z_W.
struct TruthSample {
  double t{0.0};                                            ///< s
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};            ///< m
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};            ///< m/s
  Eigen::Vector3d a_WB{Eigen::Vector3d::Zero()};            ///< m/s^2
  Eigen::Quaterniond q_WB{Eigen::Quaterniond::Identity()};  ///< body -> world
  Eigen::Vector3d omega_B{Eigen::Vector3d::Zero()};         ///< rad/s
};

/// Closed-form truth of a TrajectoryShape.
class TruthTrajectory {
 public:
  explicit TruthTrajectory(TrajectoryShape shape) : shape_(std::move(shape)) {}
  [[nodiscard]] TruthSample At(double t) const;

 private:
  TrajectoryShape shape_;
};

}  // namespace deltabench::estimator::test
