#pragma once

#include <Eigen/Core>

namespace deltabench::messages {

/// References from the planner, for the base and the end-effector.
struct Reference {
  Eigen::Vector3d p_WB{Eigen::Vector3d::Zero()};  ///< m
  Eigen::Vector3d v_WB{Eigen::Vector3d::Zero()};  ///< m/s
  Eigen::Vector3d a_WB{Eigen::Vector3d::Zero()};  ///< m/s^2
  Eigen::Vector3d j_WB{Eigen::Vector3d::Zero()};  ///< m/s^3
  double yaw{0.0};                                ///< rad
  double yaw_rate{0.0};                           ///< rad/s

  /// End-effector reference: in frame A (relative to the arm base) or in the world.
  enum class EffectorFrame { kArm, kWorld };
  EffectorFrame effector_frame{EffectorFrame::kArm};
  Eigen::Vector3d p_E{0.0, 0.0, -0.11};          ///< m, in effector_frame
  Eigen::Vector3d v_E{Eigen::Vector3d::Zero()};  ///< m/s
  Eigen::Vector3d a_E{Eigen::Vector3d::Zero()};  ///< m/s^2
};

}  // namespace deltabench::messages
