#include "estimator/test/truth_trajectory.h"

#include <cmath>

namespace deltabench::estimator::test {
namespace {

// value and first two derivatives of a sum of sines
struct Signal {
  double x{0.0};
  double dx{0.0};
  double ddx{0.0};
};

Signal Evaluate(const std::vector<Sine>& terms, double t) {
  Signal s;
  for (const Sine& term : terms) {
    const double arg = term.omega * t + term.phase;
    const double sin_arg = std::sin(arg);
    const double cos_arg = std::cos(arg);
    s.x += term.amplitude * sin_arg;
    s.dx += term.amplitude * term.omega * cos_arg;
    s.ddx -= term.amplitude * term.omega * term.omega * sin_arg;
  }
  return s;
}

}  // namespace

TrajectoryShape TrajectoryShape::Moving() {
  TrajectoryShape shape;
  shape.position_offset = Eigen::Vector3d(0.0, 0.0, 1.5);
  shape.position[0] = {{1.2, 1.2, 0.0}, {0.15, 3.1, 0.4}};
  shape.position[1] = {{1.0, 1.5, 0.5}, {0.1, 2.7, 1.3}};
  shape.position[2] = {{0.3, 0.9, 0.2}};
  shape.euler[0] = {{0.2, 1.1, 0.0}, {0.05, 4.0, 0.7}};
  shape.euler[1] = {{0.15, 0.8, 1.0}, {0.04, 3.3, 0.1}};
  shape.euler[2] = {{0.5, 0.4, 0.3}};
  shape.yaw_rate = 0.3;
  return shape;
}

TrajectoryShape TrajectoryShape::Static() {
  TrajectoryShape shape;
  shape.position_offset = Eigen::Vector3d(0.2, -0.3, 1.0);
  shape.euler_offset = Eigen::Vector3d(0.05, -0.03, 0.8);
  return shape;
}

TruthSample TruthTrajectory::At(double t) const {
  TruthSample s;
  s.t = t;
  for (int i = 0; i < 3; ++i) {
    const Signal axis = Evaluate(shape_.position[i], t);
    s.p_WB[i] = shape_.position_offset[i] + axis.x;
    s.v_WB[i] = axis.dx;
    s.a_WB[i] = axis.ddx;
  }
  const Signal roll = Evaluate(shape_.euler[0], t);
  const Signal pitch = Evaluate(shape_.euler[1], t);
  const Signal yaw = Evaluate(shape_.euler[2], t);
  const double phi = shape_.euler_offset[0] + roll.x;
  const double theta = shape_.euler_offset[1] + pitch.x;
  const double psi = shape_.euler_offset[2] + yaw.x + shape_.yaw_rate * t;
  const double dphi = roll.dx;
  const double dtheta = pitch.dx;
  const double dpsi = yaw.dx + shape_.yaw_rate;
  // R_WB = Rz(psi) Ry(theta) Rx(phi); body rates of the ZYX angles
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()));
  s.omega_B = Eigen::Vector3d(dphi - dpsi * std::sin(theta),
                              dtheta * std::cos(phi) + dpsi * std::cos(theta) * std::sin(phi),
                              -dtheta * std::sin(phi) + dpsi * std::cos(theta) * std::cos(phi));
  return s;
}

}  // namespace deltabench::estimator::test
