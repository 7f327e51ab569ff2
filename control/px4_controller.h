#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "control/arm_controller.h"
#include "control/controller.h"
#include "control/hover_thrust_estimator.h"
#include "control/outer_loop_schedule.h"
#include "control/vehicle_model.h"
#include "common/param_spec.h"

namespace deltabench::control {

/// PX4's multicopter position and attitude control parameters (defaults = PX4 defaults),
/// expressed in ENU/FLU. PX4 uses NED; only the vertical signs differ: "up" limits are
/// along +z_W here.
struct Px4Config {
  // position loop (P)
  double xy_p{0.95};  ///< 1/s, MPC_XY_P
  double z_p{1.0};    ///< 1/s, MPC_Z_P
  // velocity loop (PID, output acceleration)
  double xy_vel_p{1.8};               ///< 1/s, MPC_XY_VEL_P_ACC
  double xy_vel_i{0.4};               ///< 1/s^2, MPC_XY_VEL_I_ACC
  double xy_vel_d{0.2};               ///< -, MPC_XY_VEL_D_ACC (on the measured acceleration)
  double z_vel_p{4.0};                ///< 1/s, MPC_Z_VEL_P_ACC
  double z_vel_i{2.0};                ///< 1/s^2, MPC_Z_VEL_I_ACC
  double z_vel_d{0.0};                ///< -, MPC_Z_VEL_D_ACC
  double vel_derivative_cutoff{5.0};  ///< Hz, MPC_VELD_LP, low-pass on the acceleration
  // limits
  double xy_vel_max{12.0};       ///< m/s, MPC_XY_VEL_MAX (horizontal speed of the setpoint)
  double z_vel_max_up{3.0};      ///< m/s, MPC_Z_VEL_MAX_UP
  double z_vel_max_down{1.5};    ///< m/s, MPC_Z_VEL_MAX_DN
  double xy_acc_max{5.0};        ///< m/s^2, MPC_ACC_HOR_MAX on the acceleration setpoint (0: off)
  double z_acc_max_up{4.0};      ///< m/s^2, MPC_ACC_UP_MAX (0: off)
  double z_acc_max_down{3.0};    ///< m/s^2, MPC_ACC_DOWN_MAX (0: off)
  double tilt_max{M_PI / 4.0};   ///< rad, MPC_TILTMAX_AIR (45°)
  double thrust_min{0.12};       ///< fraction of the max collective thrust, MPC_THR_MIN
  double thrust_max{1.0};        ///< fraction of the max collective thrust, MPC_THR_MAX
  double thrust_xy_margin{0.3};  ///< fraction kept for horizontal control, MPC_THR_XY_MARG
  // attitude loop (quaternion P, output body rates)
  double roll_p{6.5};      ///< 1/s, MC_ROLL_P
  double pitch_p{6.5};     ///< 1/s, MC_PITCH_P
  double yaw_p{2.8};       ///< 1/s, MC_YAW_P
  double yaw_weight{0.4};  ///< -, MC_YAW_WEIGHT (tilt priority)
  Eigen::Vector3d rate_max{220.0 * M_PI / 180.0, 220.0 * M_PI / 180.0,
                           200.0 * M_PI / 180.0};  ///< rad/s, MC_{ROLL,PITCH,YAW}RATE_MAX
  // hover thrust and its estimator
  /// fraction of the max collective thrust, MPC_THR_HOVER, in (0, 1); <= 0 (the default):
  /// m_B g / (4 k_f ω_max²) from the believed vehicle mass (base + arm, no payload), as
  /// identification of the vehicle would set it (0.500 for model.md's vehicle; PX4's
  /// default is 0.5)
  double hover_thrust{0.0};
  bool hover_thrust_estimator{true};  ///< MPC_USE_HTE: estimate the hover thrust in flight
  HoverThrustEstimatorConfig hte;     ///< HTE_* parameters (PX4's defaults)
};

/// The px4 controller's keys (px4.*, px4.hte.*), each with its unit, range and help.
const params::SpecList<Px4Config>& Px4Specs();

/// The "px4" baseline: PX4's multicopter cascade with no disturbance estimate.
///
/// Outer loop (position + velocity, at `outer_loop_rate`, scheduled from observation.t):
///   v_sp = v_d + K_p (p_d − p), horizontal norm limited with priority on the position
///          term, vertical clamped to [−z_vel_max_down, z_vel_max_up];
///   a_sp = a_d + K_vp (v_sp − v) + ∫K_vi (v_sp − v) − K_vd v̇,
///          v̇ = R_WB f_B − g z_W from the IMU, low-passed at vel_derivative_cutoff;
///   z_B,d = normalize(a_x, a_y, g) tilted at most tilt_max, T = h T_max (1 + a_z/g) / z_B,d·z_W
///          (PX4's thrust law with the hover thrust h, normalised; altitude priority: the
///          vertical thrust is kept when the tilt is limited), then T >= T_min and the
///          thrust vector limited with vertical priority keeping a horizontal margin (PX4).
///          h starts at hover_thrust (default m_B g / T_max, m_B = VehicleModel::mass: the
///          vehicle without payload) and follows the hover-thrust estimator (below).
///   Anti-windup: vertical integrator frozen at the thrust (or acceleration) limits and
///   clamped to ±g; horizontal tracking anti-windup with gain 2/K_vp on what the produced
///   horizontal acceleration a_xy,prod = T_xy g / (h T_max) lacks of a_sp,xy (run only while
///   |a_sp,xy| > |a_xy,prod|, PX4). a_xy,prod = a_sp,xy (1 + a_z/g) even without any limit,
///   so a vertical setpoint a_z < 0 held at steady state (h below the thrust that holds
///   altitude, e.g. in wind, whose rotor drag lifts) biases the velocity error by
///   (2/K_vp) |a_z|/g a_sp,xy; PX4 removes that cause with its hover-thrust estimator.
/// Hover-thrust estimator (hover_thrust_estimator, on by default): HoverThrustEstimator on
///   each new IMU sample with a_z = (R_WB f_B)_z − g and T_z = k_f Σ ω_cmd² (R_WB)_zz / T_max
///   (the motor commands of Observation::motor_command, the believed k_f); while its
///   estimate is valid, h follows it and the vertical integrator absorbs the change so the
///   vertical thrust is unchanged (bumpless): a_z' = (g + a_z) h / h' − g. At steady state
///   the vertical integrator returns to 0 and h T_max is the vertical thrust that holds
///   altitude (payload, wind lift and thrust-coefficient errors included).
/// Attitude loop (every Update): setpoint from the thrust direction and the reference yaw
/// (x_B,d = normalize(y_C × z_B,d)); PX4's tilt-priority quaternion P controller (yaw
/// error weighted by yaw_weight, yaw gain compensated), plus the yaw-rate feed-forward
/// R_WBᵀ (0, 0, ψ̇_d), clamped to rate_max. Output: Command.thrust = |T_vec| and
/// Command.body_rates; the arm part comes from an ArmController.
class Px4Controller : public Controller {
 public:
  /// Throws std::invalid_argument for a non-positive mass, gain or rate, or a tilt outside
  /// (0, 90°).
  Px4Controller(const Px4Config& config, const ArmControllerConfig& arm_config,
                const VehicleModel& vehicle, double outer_loop_rate = 100.0);

  void Reset() override;
  Command Update(const Observation& observation, const Reference& reference) override;
  [[nodiscard]] std::string name() const override { return "px4"; }
  /// The flight computer is told the payload changed: PX4 has no payload parameter, so the
  /// change Δm = mass_kg − the previous belief moves the hover thrust (MPC_THR_HOVER, and
  /// the estimate) by Δm g / T_max at once, the integrators keeping their state (the thrust
  /// steps). The belief at construction is not used: the thrust law starts from m_B.
  bool SetPayloadBelief(double mass_kg) override;
  /// Starts at the trim: h = the trim's vertical thrust (k_f Σ ω² along the trim attitude,
  /// normalised) with the estimator converged there (hover_thrust_estimator; otherwise h
  /// keeps its initial value and the vertical integrator holds the difference), the
  /// velocity integrator at the acceleration setpoint that thrust vector implies
  /// (a_xy = g T_xy / T_z, a_z = T_z / (h T_max / g) − g, less the reference feed-forward
  /// and the P term at the trim's state), the acceleration filter at zero.
  bool Trim(const TrimPoint& trim) override;

  /// Attitude setpoint of the last outer-loop step (body -> world).
  [[nodiscard]] const Eigen::Quaterniond& attitude_setpoint() const { return q_WB_sp_; }
  /// Thrust vector setpoint [N, W] of the last outer-loop step.
  [[nodiscard]] const Eigen::Vector3d& thrust_setpoint_W() const { return thrust_W_; }
  /// Velocity setpoint [m/s, W] of the last outer-loop step.
  [[nodiscard]] const Eigen::Vector3d& velocity_setpoint_W() const { return v_sp_W_; }
  /// Velocity-loop integrator [m/s^2, W].
  [[nodiscard]] const Eigen::Vector3d& velocity_integral() const { return vel_int_; }
  /// Hover thrust the thrust law uses (normalised: fraction of the max collective thrust).
  [[nodiscard]] double hover_thrust() const { return hover_thrust_; }
  [[nodiscard]] const HoverThrustEstimator& hover_thrust_estimator() const { return hte_; }
  [[nodiscard]] const ArmController& arm() const { return arm_; }

 private:
  void OuterLoop(const Observation& observation, const Reference& reference, double dt);
  /// h -> h_new with the vertical integrator moved so the last vertical thrust is kept.
  void UpdateHoverThrust(double h_new);
  /// The vehicle mass the hover thrust implies [kg]: h T_max / g.
  [[nodiscard]] double HoverMass() const;
  [[nodiscard]] Eigen::Vector3d AttitudeLoop(const Eigen::Quaterniond& q_WB, double yaw_rate) const;

  Px4Config config_;
  VehicleModel vehicle_;
  OuterLoopSchedule schedule_;
  ArmController arm_;
  double hover_thrust_initial_;  // normalised, h at Reset
  HoverThrustEstimator hte_;
  // state (all reset by Reset)
  bool started_{false};  // an outer step has run (filters and estimates initialised)
  double hover_thrust_{0.5};
  double last_imu_stamp_{-1.0};
  Eigen::Vector3d acc_sp_{Eigen::Vector3d::Zero()};  // last acceleration setpoint (W)
  Eigen::Vector3d vel_int_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d acc_filtered_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_sp_W_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d thrust_W_{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q_WB_sp_{Eigen::Quaterniond::Identity()};
};

}  // namespace deltabench::control
