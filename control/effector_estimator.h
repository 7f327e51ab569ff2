#pragma once

#include <Eigen/Core>
#include <complex>
#include <string>

#include "control/butterworth.h"
#include "kinematics/delta_kinematics.h"

namespace deltabench::control {

// The delta arm's kinematics (kinematics/), as the controllers name it.
using kinematics::DeltaGeometry;
using kinematics::DeltaKinematics;

/// How the end-effector force is high-passed (model.md §4).
enum class EffectorHighPass {
  /// high = 1 - Butterworth LP at the cut-off (sums with that LP to exactly 1; default)
  kComplementary,
  /// plain second-order Butterworth HP (sums with a Butterworth LP to a null at f_c)
  kButterworth,
};

/// Parameters of the end-effector acceleration / reaction estimate.
struct EffectorEstimatorConfig {
  double payload_mass{0.2};  ///< kg, the controller's belief of the payload mass
  /// kg, believed mass that moves with the platform besides the payload (platform plus the
  /// effective share of the lower links); 0 to count the payload only, as model.md §4
  double moving_mass{0.0};
  double rate_hz{100.0};                ///< Hz, servo feedback rate (one Update per sample)
  double acceleration_cutoff_hz{20.0};  ///< Hz, Butterworth LP on the differentiated velocity
  double high_pass_cutoff_hz{1.0};      ///< Hz, split between the NDOB band and this one
  EffectorHighPass high_pass{EffectorHighPass::kComplementary};
};

/// Throws std::invalid_argument naming `<key>.<field>` unless the masses are finite and
/// >= 0, rate_hz > 0 and both cut-offs lie in (0, rate_hz / 2).
void ValidateEffectorEstimatorConfig(const EffectorEstimatorConfig& config,
                                     const std::string& key = "effector_estimator");

/// The high-frequency end-effector disturbance of model.md §4, from the servo encoders.
///
/// Per servo sample k (period T = 1 / rate_hz):
///   v_AE[k]  = J(q[k]) q_dot[k]                       closed-form velocity, frame A
///   a_AE[k]  = LP((v_AE[k] - v_AE[k-1]) / T)           backward difference, Butterworth LP
///   f_end    = (m_payload + m_moving) R_WA a_AE        force on the payload, world
///   f_high   = -HP(f_end)                              its reaction on the base, fast part
///   tau_high = (R_WA p_AE) x f_high                    moment about the arm base, world
/// The sign: the platform pushes the payload with f_end, so the base feels -f_end; only the
/// part above high_pass_cutoff_hz is kept (the NDOB sees the slow part). The rotation of
/// frame A and the base's own acceleration are not part of p_ddot_AE (relative motion
/// only, as model.md §4; the payload's weight and the slow part of its reaction are the
/// NDOB's, the controllers' mass being m_B without the payload).
///
/// At a singular or unreadable configuration (Jacobian or forward kinematics fail) the last
/// valid velocity and position are held and valid() is false; outputs stay finite.
class EffectorEstimator {
 public:
  /// Throws std::invalid_argument as ValidateEffectorEstimatorConfig or for a bad geometry.
  EffectorEstimator(const EffectorEstimatorConfig& config, const DeltaGeometry& geometry);

  /// Back to rest: the next sample's velocity becomes the reference for the derivative
  /// (first acceleration zero), filters at rest, outputs zero.
  void Reset();

  /// One servo sample: joint angles q [rad], joint rates q_dot [rad/s] and the arm-base
  /// attitude R_WA (arm frame A -> world; A is parallel to the body frame B).
  void Update(const Eigen::Vector3d& q, const Eigen::Vector3d& q_dot, const Eigen::Matrix3d& R_WA);

  [[nodiscard]] const Eigen::Vector3d& p_AE() const { return p_AE_; }  ///< m, frame A
  [[nodiscard]] const Eigen::Vector3d& v_AE() const { return v_AE_; }  ///< m/s, frame A
  /// Filtered relative acceleration p_ddot_AE [m/s^2, frame A].
  [[nodiscard]] const Eigen::Vector3d& a_AE() const { return a_filter_.output(); }
  [[nodiscard]] const Eigen::Vector3d& f_end() const { return f_end_; }        ///< N, world
  [[nodiscard]] const Eigen::Vector3d& f_high() const { return f_high_; }      ///< N, world
  [[nodiscard]] const Eigen::Vector3d& tau_high() const { return tau_high_; }  ///< N m, world
  /// Whether the last sample gave a valid velocity and position (false: held values).
  [[nodiscard]] bool valid() const { return valid_; }
  [[nodiscard]] const EffectorEstimatorConfig& config() const { return config_; }
  /// A new payload-mass belief [kg, >= 0, finite; otherwise ignored], used from the next
  /// Update; the filters keep their state.
  void set_payload_mass(double mass_kg) {
    if (mass_kg >= 0.0 && mass_kg < 1e6) config_.payload_mass = mass_kg;
  }

  /// Gain of the acceleration chain (backward difference, then LP) relative to the true
  /// acceleration, for a velocity sinusoid of frequency f [Hz] sampled exactly:
  /// ((1 - e^{-jwT}) / (jwT)) LP(e^{jwT}). Its argument is the estimate's phase lag.
  [[nodiscard]] std::complex<double> AccelerationResponse(double frequency_hz) const;

 private:
  EffectorEstimatorConfig config_;
  DeltaKinematics kinematics_;
  Butterworth2<Eigen::Vector3d> a_filter_;
  ComplementarySplit<Eigen::Vector3d> split_;
  Butterworth2<Eigen::Vector3d> high_pass_;
  bool started_{false};
  bool valid_{false};
  Eigen::Vector3d p_AE_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_AE_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d f_end_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d f_high_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d tau_high_{Eigen::Vector3d::Zero()};
};

}  // namespace deltabench::control
