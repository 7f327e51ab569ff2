#include "physics/servo_profile.h"

#include <algorithm>

namespace deltabench::physics {

void ServoProfile::SetCommand(double q_dot_cmd) {
  command_ = std::clamp(q_dot_cmd, -config_.velocity_limit, config_.velocity_limit);
}

double ServoProfile::Advance() {
  const double max_change = config_.profile_acceleration * dt_;
  velocity_ += std::clamp(command_ - velocity_, -max_change, max_change);
  return velocity_;
}

}  // namespace deltabench::physics
