#include "control/px4_controller.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "common/number_text.h"
#include "control/attitude_control.h"

namespace deltabench::control {
namespace {

// v0 + s·v1 with the largest s in [0, 1] such that the norm stays <= max; v0 alone is
// scaled to max if it is already too long (priority on v0).
Eigen::Vector2d ConstrainXY(const Eigen::Vector2d& v0, const Eigen::Vector2d& v1, double max) {
  if ((v0 + v1).norm() <= max) return v0 + v1;
  if (v0.norm() >= max) return v0.normalized() * max;
  // |v0 + s v1| = max, s in (0, 1): a s^2 + b s + c = 0
  const double a = v1.squaredNorm();
  const double b = 2.0 * v0.dot(v1);
  const double c = v0.squaredNorm() - max * max;
  const double s = (-b + std::sqrt(std::max(b * b - 4.0 * a * c, 0.0))) / (2.0 * a);
  return v0 + s * v1;
}

double InitialHoverThrust(const Px4Config& config, const VehicleModel& vehicle) {
  if (config.hover_thrust > 0.0) return config.hover_thrust;
  const double full = vehicle.MaxCollectiveThrust();
  return full > 0.0 ? vehicle.mass * vehicle.gravity / full : 0.5;
}

// the hover-thrust estimator `hte` fed on a new IMU sample (stamp after *last_imu_stamp):
// the vertical acceleration acc_W.z() against the vertical thrust the motors were
// commanded (rotor coefficient k_f, largest collective thrust_full); returns whether
// there was a new sample
bool FeedHoverThrust(const Observation& observation, const Eigen::Matrix3d& R_WB,
                     const Eigen::Vector3d& acc_W, double k_f, double thrust_full, double dt,
                     double* last_imu_stamp, HoverThrustEstimator* hte) {
  if (!(observation.imu_stamp >= 0.0 && observation.imu_stamp != *last_imu_stamp)) return false;
  const Eigen::Vector3d& v = observation.estimate.v_WB;
  const double dt_sample = *last_imu_stamp >= 0.0 && observation.imu_stamp > *last_imu_stamp
                               ? observation.imu_stamp - *last_imu_stamp
                               : dt;
  *last_imu_stamp = observation.imu_stamp;
  const double thrust_allocated = k_f * observation.motor_command.squaredNorm();
  const double thrust_z = thrust_allocated * R_WB(2, 2) / thrust_full;
  hte->Update(acc_W.z(), thrust_z, v.head<2>().norm(), v.z(), dt_sample);
  return true;
}

// the velocity setpoint from the position term and the reference velocity, limited
// (horizontal: priority on the position term)
Eigen::Vector3d VelocitySetpoint(const Eigen::Vector3d& v_sp_position, const Eigen::Vector3d& v_ref,
                                 const Px4Config& config) {
  Eigen::Vector3d v_sp;
  v_sp.head<2>() = ConstrainXY(v_sp_position.head<2>(), v_ref.head<2>(), config.xy_vel_max);
  v_sp.z() = std::clamp(v_sp_position.z() + v_ref.z(), -config.z_vel_max_down, config.z_vel_max_up);
  return v_sp;
}

// the acceleration setpoint within the acceleration limits, and whether its vertical part
// was clamped
struct LimitedAcceleration {
  Eigen::Vector3d value;
  bool z_clamped_up{false};
  bool z_clamped_down{false};
};

LimitedAcceleration LimitAcceleration(const Eigen::Vector3d& acc_sp, const Px4Config& config) {
  LimitedAcceleration acc;
  acc.value = acc_sp;
  Eigen::Vector3d& acc_limited = acc.value;
  if (config.xy_acc_max > 0.0 && acc_limited.head<2>().norm() > config.xy_acc_max) {
    acc_limited.head<2>() *= config.xy_acc_max / acc_limited.head<2>().norm();
  }
  if (config.z_acc_max_up > 0.0 && acc_limited.z() > config.z_acc_max_up) {
    acc_limited.z() = config.z_acc_max_up;
    acc.z_clamped_up = true;
  }
  if (config.z_acc_max_down > 0.0 && acc_limited.z() < -config.z_acc_max_down) {
    acc_limited.z() = -config.z_acc_max_down;
    acc.z_clamped_down = true;
  }
  return acc;
}

// acceleration -> thrust [N] for the mass m: attitude from the horizontal part against g,
// tilt-limited; the collective keeps the vertical acceleration (altitude priority)
Eigen::Vector3d ThrustFor(const Eigen::Vector3d& acc, double m, double g, double tilt_max,
                          double thrust_min) {
  Eigen::Vector3d body_z = Eigen::Vector3d(acc.x(), acc.y(), g).normalized();
  body_z = LimitTilt(body_z, tilt_max);
  double collective = m * (acc.z() + g) / body_z.z();
  collective = std::max(collective, thrust_min);
  return body_z * collective;
}

// the thrust limited to thrust_max with vertical priority, keeping a horizontal margin
Eigen::Vector3d LimitThrust(Eigen::Vector3d thrust, double thrust_max, double margin) {
  const double thrust_xy_norm = thrust.head<2>().norm();
  const double allocated_xy = std::min(thrust_xy_norm, margin);
  const double thrust_z_max =
      std::sqrt(std::max(thrust_max * thrust_max - allocated_xy * allocated_xy, 0.0));
  thrust.z() = std::min(thrust.z(), thrust_z_max);
  const double thrust_xy_max =
      std::sqrt(std::max(thrust_max * thrust_max - thrust.z() * thrust.z(), 0.0));
  if (thrust_xy_norm > thrust_xy_max) {
    thrust.head<2>() *= thrust_xy_max / thrust_xy_norm;
  }
  return thrust;
}

// horizontal tracking anti-windup on what the produced acceleration lacks (PX4: the
// thrust's horizontal part times g / h; run only while the setpoint is the longer): what
// to take off the horizontal velocity error
Eigen::Vector2d XyTrackingWindup(const Eigen::Vector3d& acc_sp, const Eigen::Vector3d& thrust,
                                 double m, double xy_vel_p) {
  const Eigen::Vector2d acc_produced_xy = thrust.head<2>() / m;
  const Eigen::Vector2d acc_sp_xy = acc_sp.head<2>();
  const Eigen::Vector2d acc_kept_xy =
      acc_sp_xy.squaredNorm() > acc_produced_xy.squaredNorm() ? acc_produced_xy : acc_sp_xy;
  return (2.0 / xy_vel_p) * (acc_sp_xy - acc_kept_xy);
}

}  // namespace

Px4Controller::Px4Controller(const Px4Config& config, const ArmControllerConfig& arm_config,
                             const VehicleModel& vehicle, double outer_loop_rate)
    : config_(config),
      vehicle_(vehicle),
      schedule_(outer_loop_rate > 0.0 ? 1.0 / outer_loop_rate : 0.0),
      arm_(arm_config, vehicle),
      hover_thrust_initial_(InitialHoverThrust(config, vehicle)),
      hte_(config.hte, std::clamp(hover_thrust_initial_, 1e-3, 0.999),
           vehicle.gravity > 0.0 ? vehicle.gravity : 9.81) {
  if (!(outer_loop_rate > 0.0)) {
    throw std::invalid_argument("Px4Controller: outer_loop_rate must be > 0 Hz");
  }
  if (!(vehicle.mass > 0.0) || !(vehicle.gravity > 0.0) ||
      !(vehicle.MaxCollectiveThrust() > 0.0)) {
    throw std::invalid_argument("Px4Controller: mass, gravity and thrust must be positive");
  }
  if (!(hover_thrust_initial_ > 0.0 && hover_thrust_initial_ < 1.0)) {
    throw std::invalid_argument(
        "px4: the hover thrust " + FormatShort(hover_thrust_initial_) + " (" +
        params::KeyOf(Px4Specs(), &Px4Config::hover_thrust) +
        ", or else the believed weight over the largest thrust: m_B g / (4 k_f omega_max^2)) "
        "must be in (0, 1): the vehicle must be able to hover");
  }
  // the keyed fields (Px4Specs), then the fields no key sets
  params::Check(config, Px4Specs());
  if (!(config.yaw_weight > 0.0) || !(config.yaw_weight <= 1.0) ||
      !(config.vel_derivative_cutoff >= 0.0) || !(config.rate_max.minCoeff() > 0.0)) {
    throw std::invalid_argument(
        "Px4Controller: need yaw_weight in (0, 1], vel_derivative_cutoff >= 0 and rate_max > 0");
  }
  if (!(config.thrust_min >= 0.0) || !(config.thrust_max > config.thrust_min) ||
      !(config.thrust_max <= 1.0) || !(config.thrust_xy_margin >= 0.0)) {
    throw std::invalid_argument(
        "Px4Controller: need 0 <= thrust_min < thrust_max <= 1, thrust_xy_margin >= 0");
  }
  if (!(config.xy_acc_max >= 0.0) || !(config.z_acc_max_up >= 0.0) ||
      !(config.z_acc_max_down >= 0.0)) {
    throw std::invalid_argument("Px4Controller: acceleration limits must be >= 0");
  }
  Reset();
}

void Px4Controller::Reset() {
  arm_.Reset();
  hte_.Reset();
  started_ = false;
  schedule_.Reset();
  hover_thrust_ = hover_thrust_initial_;
  last_imu_stamp_ = -1.0;
  acc_sp_.setZero();
  vel_int_.setZero();
  acc_filtered_.setZero();
  v_sp_W_.setZero();
  thrust_W_.setZero();
  q_WB_sp_.setIdentity();
}

Command Px4Controller::Update(const Observation& observation, const Reference& reference) {
  // outer loop on its own schedule, from the controller's clock
  if (const std::optional<double> dt = schedule_.Due(observation.t)) {
    OuterLoop(observation, reference, *dt);
    started_ = true;
  }

  Command command;
  command.thrust = thrust_W_.norm();
  command.body_rates = AttitudeLoop(observation.estimate.q_WB.normalized(), reference.yaw_rate);
  command.servo_velocity = arm_.Update(observation, reference);
  return command;
}

double Px4Controller::HoverMass() const {
  return hover_thrust_ * vehicle_.MaxCollectiveThrust() / vehicle_.gravity;
}

void Px4Controller::UpdateHoverThrust(double h_new) {
  // keep the vertical thrust h (g + a_z) of the last setpoint: the integrator takes the
  // difference, a_z' = (g + a_z) h / h' - g
  const double g = vehicle_.gravity;
  const double a_z = acc_sp_.z();
  vel_int_.z() += (g + a_z) * hover_thrust_ / h_new - g - a_z;
  vel_int_.z() = std::clamp(vel_int_.z(), -g, g);
  hover_thrust_ = h_new;
}

bool Px4Controller::SetPayloadBelief(double mass_kg) {
  const double change = mass_kg - vehicle_.payload_mass;
  vehicle_.payload_mass = mass_kg;
  const double h = hover_thrust_ + change * vehicle_.gravity / vehicle_.MaxCollectiveThrust();
  hte_.SetEstimate(h);
  hover_thrust_ = config_.hover_thrust_estimator ? hte_.hover_thrust() : std::clamp(h, 0.01, 0.99);
  return true;
}

bool Px4Controller::Trim(const TrimPoint& trim) {
  Reset();
  const double g = vehicle_.gravity;
  const double thrust_full = vehicle_.MaxCollectiveThrust();
  const Eigen::Quaterniond q = trim.q_WB.normalized();
  // the thrust the flight computer commanded, along the trim attitude
  const double thrust = vehicle_.k_f * trim.motor_omega.squaredNorm();
  const Eigen::Vector3d thrust_W = thrust * (q * Eigen::Vector3d::UnitZ());
  if (!(thrust_W.z() > 0.0)) return false;
  if (config_.hover_thrust_estimator) {
    hte_.ResetConverged(thrust_W.z() / thrust_full, schedule_.period());
    hover_thrust_ = hte_.hover_thrust();
  }
  // the acceleration setpoint that gives this thrust vector (PX4's thrust law inverted)
  Eigen::Vector3d a_trim;
  a_trim.head<2>() = g * thrust_W.head<2>() / thrust_W.z();
  a_trim.z() = thrust_W.z() / HoverMass() - g;
  // the velocity PID at the trim's state: a_sp = a_d + K_vp (v_sp - v) + I (no acceleration)
  const Eigen::Vector3d kvp(config_.xy_vel_p, config_.xy_vel_p, config_.z_vel_p);
  const Reference& ref = trim.reference;
  // the integrator holds what the steady force needs, not the position error of a start away
  // from the reference (on the reference the two agree)
  const Eigen::Vector3d v_sp_position = Eigen::Vector3d::Zero();
  const Eigen::Vector3d v_sp = VelocitySetpoint(v_sp_position, ref.v_WB, config_);
  vel_int_ = a_trim - ref.a_WB - kvp.cwiseProduct(v_sp - trim.v_WB);
  vel_int_.z() = std::clamp(vel_int_.z(), -g, g);
  // an axis without integral action has no integrator to wind
  const Eigen::Vector3d kvi(config_.xy_vel_i, config_.xy_vel_i, config_.z_vel_i);
  for (int i = 0; i < 3; ++i) {
    if (!(kvi(i) > 0.0)) vel_int_(i) = 0.0;
  }
  acc_filtered_.setZero();
  acc_sp_ = a_trim;
  v_sp_W_ = v_sp;
  thrust_W_ = thrust_W;
  q_WB_sp_ = BodyZToAttitude(thrust_W.normalized(), ref.yaw);
  started_ = true;
  return true;
}

void Px4Controller::OuterLoop(const Observation& observation, const Reference& reference,
                              double dt) {
  const double g = vehicle_.gravity;
  const double thrust_full = vehicle_.MaxCollectiveThrust();
  const double thrust_min = config_.thrust_min * thrust_full;
  const double thrust_max = config_.thrust_max * thrust_full;
  const Eigen::Vector3d& p = observation.estimate.p_WB;
  const Eigen::Vector3d& v = observation.estimate.v_WB;
  const Eigen::Matrix3d R_WB = observation.estimate.q_WB.normalized().toRotationMatrix();

  // measured acceleration (world) from the IMU
  const Eigen::Vector3d acc_W = R_WB * (observation.specific_force_B - observation.estimate.accel_bias_B) - g * Eigen::Vector3d::UnitZ();

  // hover-thrust estimate on each new IMU sample
  if (config_.hover_thrust_estimator && FeedHoverThrust(observation, R_WB, acc_W, vehicle_.k_f,
                                                        thrust_full, dt, &last_imu_stamp_, &hte_)) {
    if (hte_.valid() && hte_.hover_thrust() != hover_thrust_) UpdateHoverThrust(hte_.hover_thrust());
  }
  const double m = HoverMass();

  // the measured acceleration low-passed (the D term)
  if (!started_ || config_.vel_derivative_cutoff <= 0.0) {
    acc_filtered_ = acc_W;
  } else {
    const double tau = 1.0 / (2.0 * M_PI * config_.vel_derivative_cutoff);
    acc_filtered_ += (dt / (tau + dt)) * (acc_W - acc_filtered_);
  }

  // position P -> velocity setpoint, limited (horizontal: priority on the position term)
  const Eigen::Vector3d kp(config_.xy_p, config_.xy_p, config_.z_p);
  const Eigen::Vector3d v_sp_position = kp.cwiseProduct(reference.p_WB - p);
  const Eigen::Vector3d v_sp = VelocitySetpoint(v_sp_position, reference.v_WB, config_);
  v_sp_W_ = v_sp;

  // velocity PID -> acceleration setpoint
  const Eigen::Vector3d kvp(config_.xy_vel_p, config_.xy_vel_p, config_.z_vel_p);
  const Eigen::Vector3d kvi(config_.xy_vel_i, config_.xy_vel_i, config_.z_vel_i);
  const Eigen::Vector3d kvd(config_.xy_vel_d, config_.xy_vel_d, config_.z_vel_d);
  vel_int_.z() = std::clamp(vel_int_.z(), -g, g);
  Eigen::Vector3d vel_error = v_sp - v;
  const Eigen::Vector3d acc_sp =
      reference.a_WB + kvp.cwiseProduct(vel_error) + vel_int_ - kvd.cwiseProduct(acc_filtered_);
  acc_sp_ = acc_sp;

  const LimitedAcceleration acc = LimitAcceleration(acc_sp, config_);
  Eigen::Vector3d thrust = ThrustFor(acc.value, m, g, config_.tilt_max, thrust_min);

  // vertical anti-windup: stop integrating into a limit
  if ((thrust.z() <= thrust_min && vel_error.z() <= 0.0) ||
      (thrust.z() >= thrust_max && vel_error.z() >= 0.0) ||
      (acc.z_clamped_up && vel_error.z() >= 0.0) || (acc.z_clamped_down && vel_error.z() <= 0.0)) {
    vel_error.z() = 0.0;
  }

  thrust = LimitThrust(thrust, thrust_max, config_.thrust_xy_margin * thrust_full);
  vel_error.head<2>() -= XyTrackingWindup(acc_sp, thrust, m, config_.xy_vel_p);
  vel_int_ += kvi.cwiseProduct(vel_error) * dt;
  vel_int_.z() = std::clamp(vel_int_.z(), -g, g);

  thrust_W_ = thrust;
  const double thrust_norm = thrust.norm();
  const Eigen::Vector3d direction =
      thrust_norm > 1e-9 ? Eigen::Vector3d(thrust / thrust_norm) : Eigen::Vector3d::UnitZ();
  q_WB_sp_ = BodyZToAttitude(direction, reference.yaw);
}

Eigen::Vector3d Px4Controller::AttitudeLoop(const Eigen::Quaterniond& q_WB, double yaw_rate) const {
  AttitudeGains gains;
  gains.roll_p = config_.roll_p;
  gains.pitch_p = config_.pitch_p;
  gains.yaw_p = config_.yaw_p;
  gains.yaw_weight = config_.yaw_weight;
  Eigen::Vector3d rates = AttitudeRates(q_WB, q_WB_sp_, gains);
  // yaw-rate feed-forward about z_W, in B
  rates += q_WB.conjugate() * Eigen::Vector3d(0.0, 0.0, yaw_rate);
  for (int a = 0; a < 3; ++a) {
    rates(a) = std::clamp(rates(a), -config_.rate_max(a), config_.rate_max(a));
  }
  return rates;
}

}  // namespace deltabench::control
