#include "bench/episode/termination.h"

#include <algorithm>
#include <cmath>

#include "common/number_text.h"

namespace deltabench::bench {
namespace {

bool Finite(const physics::TruthState& s) {
  return s.p_WB.allFinite() && s.v_WB.allFinite() && s.q_WB.coeffs().allFinite() &&
         s.omega_B.allFinite() && s.p_WE.allFinite();
}

std::string At(double t) { return " at t = " + FormatShort(t) + " s"; }

}  // namespace

double Tilt(const Eigen::Quaterniond& q_WB) {
  const double c = (q_WB * Eigen::Vector3d::UnitZ()).z();
  return std::acos(std::clamp(c, -1.0, 1.0));
}

std::optional<Termination> CheckTermination(const physics::TruthState& s, double tilt,
                                            const Eigen::Vector3d& p_ref,
                                            const EpisodeConfig& limits,
                                            const kinematics::DeltaKinematics* kin) {
  if (!Finite(s)) return Termination{EpisodeStatus::kNonFinite, "state became non-finite" + At(s.t)};
  if (tilt > limits.max_tilt) {
    return Termination{EpisodeStatus::kFlipped,
                       "tilt " + FormatDouble(tilt) + " rad > episode.max_tilt" + At(s.t)};
  }
  if (s.ground_contact) {
    return Termination{EpisodeStatus::kGroundContact, "vehicle touched the ground" + At(s.t)};
  }
  const double error = (s.p_WB - p_ref).norm();
  if (error > limits.max_position_error) {
    return Termination{EpisodeStatus::kPositionBound,
                       "base error " + FormatDouble(error) + " m > episode.max_position_error" + At(s.t)};
  }
  const double speed = s.v_WB.norm();
  if (speed > limits.max_speed) {
    return Termination{EpisodeStatus::kSpeedBound,
                       "base speed " + FormatDouble(speed) + " m/s > episode.max_speed" + At(s.t)};
  }
  if (kin != nullptr && !kin->TryJacobian(s.servo_q)) {
    return Termination{EpisodeStatus::kServoSingularity,
                       "linkage singular or outside the joint range" + At(s.t)};
  }
  return std::nullopt;
}

}  // namespace deltabench::bench
