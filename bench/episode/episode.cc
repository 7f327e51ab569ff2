#include "bench/episode/episode.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "bench/episode/event_application.h"
#include "bench/episode/plugin_controller.h"
#include "bench/episode/telemetry_recorder.h"
#include "bench/episode/termination.h"
#include "bench/io/child_process.h"
#include "bench/io/errors.h"
#include "common/number_text.h"
#include "control/inner_loop.h"
#include "control/trajectory.h"
#include "estimator/estimator_factory.h"
#include "kinematics/delta_kinematics.h"
#include "messages/estimator_inputs.h"
#include "messages/sensor_samples.h"
#include "physics/aerial_manipulator.h"
#include "physics/sensors.h"
#include "wind/mean_wind.h"
#include "wind/wind_factory.h"

namespace deltabench::bench {
namespace {

// Ticks per period of a loop at `rate` [Hz]; throws InputError naming `key` unless the
// period is a whole number of physics ticks.
std::int64_t PeriodTicks(double rate, double dt, const std::string& key) {
  const double ticks = 1.0 / (rate * dt);
  const double rounded = std::round(ticks);
  if (rounded < 1.0 || std::abs(ticks - rounded) > 1e-9 * rounded) {
    throw InputError(key + " = " + FormatDouble(rate) + " Hz: must divide the physics rate " +
                     FormatDouble(1.0 / dt) + " Hz (world.dt = " + FormatDouble(dt) + " s)");
  }
  return static_cast<std::int64_t>(rounded);
}

double ArmMass(const physics::ArmConfig& arm) {
  if (!arm.enabled) return 0.0;
  return 3.0 * (arm.servo_mass + arm.upper_arm_mass + 2.0 * arm.rod_mass) + arm.platform_mass;
}

bool Finite(const messages::Command& c) {
  return std::isfinite(c.thrust) && c.body_rates.allFinite() && c.torque_ff.allFinite() &&
         c.servo_velocity.allFinite();
}

// Checks, before the first tick, that every controller that will be flying when a belief
// event applies takes belief updates (probed on a fresh instance with the initial belief).
void CheckBeliefSupport(const ScenarioConfig& config, const control::ControllerConfig& ccfg,
                        const std::vector<Event>& events) {
  std::string current = config.controller;
  for (const Event& e : events) {
    if (e.kind == EventKind::kControllerSwitch) current = e.controller;
    if (!e.ChangesBelief()) continue;
    const std::unique_ptr<control::Controller> probe =
        MakeScenarioController(config, current, ccfg);
    if (!probe->SetPayloadBelief(ccfg.vehicle.payload_mass)) {
      EventFail(e, "controller '" + current + "' does not take payload belief updates");
    }
  }
}

// The checks of the episode's payload and belief events, before anything is built.
bool CheckPayloadAndBeliefs(const ScenarioConfig& config, const control::ControllerConfig& ccfg,
                            const std::vector<Event>& events) {
  if (config.vehicle.payload.mass > 0.0) {
    try {
      physics::AerialManipulator::CheckPayload(config.vehicle.payload, config.vehicle.world.dt);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  CheckBeliefSupport(config, ccfg, events);
  return true;
}

template <typename F>
auto AsInputError(F build) -> decltype(build()) {
  try {
    return build();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

physics::SensorConfig EpisodeSensors(const ScenarioConfig& config) {
  physics::SensorConfig scfg = config.sensors;
  scfg.imu.gravity = config.vehicle.world.gravity;
  if (scfg.ideal) scfg = physics::Noiseless(scfg);
  // the servos report their angles from their own (miscalibrated) zero, ideal or not
  scfg.encoders.zero_offset = config.vehicle.arm.calibration.servo_zero;
  return scfg;
}

// The start of an episode of `config`: for a trimmed start, the trim for the mean wind at
// the start point. Throws InputError when there is none.
EpisodeStartRecord SolveStart(const ScenarioConfig& config) {
  EpisodeStartRecord r;
  r.mode = config.episode.start;
  if (r.mode != StartMode::kTrimmed) {
    r.controller_note = "cold (episode.start = still_air)";
    return r;
  }
  const physics::VehicleConfig& v = config.vehicle;
  r.mean_wind_W = AsInputError([&] {
    return wind::MeanWindProfile(config.wind.mean).VelocityAt(v.world.initial_position.z());
  });
  r.trim = AsInputError([&] { return physics::SolveTrim(v, r.mean_wind_W, v.world.gravity); });
  if (!r.trim.converged) {
    throw InputError(
        "episode.start = trimmed: no trim for the mean wind " + FormatDouble(r.mean_wind_W.norm()) +
        " m/s (wind.speed = " + FormatDouble(config.wind.mean.speed) +
        " at its reference height) at world.initial_position: after " +
        std::to_string(r.trim.iterations) + " iterations the force residual is " +
        FormatDouble(r.trim.force_residual_W.norm()) + " N, the moment residual " +
        FormatDouble(r.trim.torque_residual_B.norm()) + " N m, rotor speeds " +
        FormatDouble(r.trim.motor_omega.minCoeff()) + " to " +
        FormatDouble(r.trim.motor_omega.maxCoeff()) + " rad/s against quad.omega_min = " +
        FormatDouble(v.quad.omega_min) + " and quad.omega_max = " + FormatDouble(v.quad.omega_max) +
        "; expected a wind and vehicle that can hover there (or episode.start = still_air)");
  }
  return r;
}

// The vehicle as the physics builds it: at the trim attitude for a trimmed start.
physics::VehicleConfig StartVehicle(const ScenarioConfig& config, const EpisodeStartRecord& start) {
  physics::VehicleConfig v = config.vehicle;
  if (start.mode == StartMode::kTrimmed) v.world.initial_attitude = start.trim.q_WB;
  return v;
}

nlohmann::ordered_json Vector(const Eigen::VectorXd& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace

nlohmann::ordered_json StartJson(const EpisodeStartRecord& start) {
  nlohmann::ordered_json j;
  j["mode"] = start.mode == StartMode::kTrimmed ? "trimmed" : "still_air";
  if (start.mode == StartMode::kTrimmed) {
    const physics::TrimSolution& t = start.trim;
    j["mean_wind_W"] = Vector(start.mean_wind_W);
    nlohmann::ordered_json trim;
    const Eigen::Quaterniond& q = t.q_WB;
    trim["q_WB"] = Vector(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
    const Eigen::Vector3d z_B = q * Eigen::Vector3d::UnitZ();
    trim["tilt_deg"] = std::acos(std::clamp(z_B.z(), -1.0, 1.0)) * 180.0 / M_PI;
    trim["thrust_N"] = t.thrust;
    trim["motor_omega"] = Vector(t.motor_omega);
    trim["aero_force_W"] = Vector(t.aero_force_W);
    trim["external_torque_B"] = Vector(t.external_torque_B);
    trim["force_residual_N"] = t.force_residual_W.norm();
    trim["torque_residual_Nm"] = t.torque_residual_B.norm();
    trim["iterations"] = t.iterations;
    j["trim"] = trim;
  }
  j["controller_trimmed"] = start.controller_trimmed;
  j["controller"] = start.controller_note;
  j["estimator"] = start.mode != StartMode::kTrimmed ? "cold: initialised at the first pose"
                   : start.estimator_started
                       ? "started at the trim state (position, zero velocity, attitude, the IMU's "
                         "turn-on biases)"
                       : "cold: initialised at the first pose (no IMU sample at t = 0)";
  return j;
}

nlohmann::ordered_json ResultJson(const EpisodeResult& result) {
  nlohmann::ordered_json j;
  j["seed"] = result.seed;
  j["status"] = StatusName(result.status);
  j["reason"] = result.reason;
  nlohmann::ordered_json m;
  for (const auto& [name, value] : MetricList(result.metrics)) m[name] = value;
  j["metrics"] = m;
  return j;
}

control::ControllerConfig ResolveControllerConfig(const ScenarioConfig& config) {
  control::ControllerConfig c = config.control;
  const physics::VehicleConfig& v = config.vehicle;
  control::VehicleModel& b = c.vehicle;
  b.mass = std::isnan(config.belief.mass) ? v.quad.mass + ArmMass(v.arm) : config.belief.mass;
  b.payload_mass =
      std::isnan(config.belief.payload_mass) ? v.payload.mass : config.belief.payload_mass;
  b.inertia_diag = v.quad.inertia_diag * config.belief.inertia_scale;
  b.arm_length = v.quad.arm_length;
  b.k_f = v.quad.k_f * config.belief.k_f_scale;
  b.km_over_kf = v.quad.km_over_kf;
  b.omega_min = v.quad.omega_min;
  b.omega_max = v.quad.omega_max;
  b.motor_time_constant = v.quad.motor_time_constant;
  b.rotor_drag = v.quad.rotor_drag;
  b.gravity = v.world.gravity;
  // the nominal arm: the calibration.* errors of the arm as built stay unknown to it
  b.arm_geometry = v.arm.geometry;
  b.arm_mount_B = v.arm.mount_B;
  return c;
}

// ---------------------------------------------------------------- set-up

/// Everything one episode owns, built in this order by the constructor.
struct Episode::State {
  State(const ScenarioConfig& c, EpisodeOptions o);

  const ScenarioConfig& config;
  EpisodeOptions options;
  double dt;
  control::ControllerConfig ccfg;
  std::vector<Event> events;
  bool checked;  // CheckPayloadAndBeliefs passed
  std::int64_t control_period;
  std::int64_t rate_period;
  std::int64_t telemetry_period;
  double rate_dt;
  std::unique_ptr<control::Controller> controller;
  control::InnerLoop inner;
  physics::SensorSuite sensors;
  physics::ServoBus bus;  // the servo commands' side of the bus
  std::unique_ptr<estimator::StateEstimator> estimator;
  std::unique_ptr<control::Trajectory> base_traj;
  std::unique_ptr<control::Trajectory> ee_traj;
  bool arm;
  kinematics::DeltaKinematics kin;
  std::unique_ptr<wind::EpisodeWind> wind;
  EpisodeStartRecord start;        // the trim (trimmed start)
  physics::VehicleConfig vehicle;  // as built: at the trim attitude when trimmed
  physics::AerialManipulator sim;
  std::unique_ptr<TelemetryRecorder> telemetry;

  // what changes as it flies
  EpisodeResult result;
  MetricsRecorder metrics;
  messages::Observation obs;
  messages::Reference ref;
  messages::Command cmd;
  Eigen::Vector3d p_WE_des{Eigen::Vector3d::Zero()};
  Eigen::Vector3d p_AE_des{Eigen::Vector3d::Zero()};  // the desired end-effector in A
  messages::TrimPoint trim_point;  // what the controller and the inner loop start at
  std::int64_t ticks{0};
  std::int64_t k{0};  // the tick the next Step runs
  bool ended{false};
  std::size_t next_event{0};
  std::string pending_events;  // applied since the last telemetry row

  void Sense(const physics::TruthState& s);
  void UpdateReference(double t);
  void ReferenceAt(double t, messages::Reference* r) const;
  void ObserveAt(std::int64_t tick, messages::Observation* o) const;
  void DesiredEffector(const physics::TruthState& s);
  void ApplyEvents(std::int64_t tick);
  void WriteRow(const physics::TruthState& s, const std::string& status);
  void Fail(EpisodeStatus status, std::string why) {
    result.status = status;
    result.reason = std::move(why);
  }
  [[nodiscard]] TickView View() const {
    return TickView{sim, ref, p_WE_des, estimator->Estimate(), sensors};
  }
};

Episode::State::State(const ScenarioConfig& c, EpisodeOptions o)
    : config(c),
      options(std::move(o)),
      dt(c.vehicle.world.dt),
      ccfg(ResolveControllerConfig(c)),
      events(ResolveEvents(c)),
      checked(CheckPayloadAndBeliefs(c, ccfg, events)),
      control_period(PeriodTicks(ccfg.outer_loop_rate, dt, "controller.outer_loop_rate")),
      rate_period(PeriodTicks(ccfg.rate.rate, dt, "rate_loop.rate")),
      telemetry_period(options.telemetry_path.empty()
                           ? 0
                           : PeriodTicks(c.episode.telemetry_rate, dt, "episode.telemetry_rate")),
      rate_dt(static_cast<double>(rate_period) * dt),
      controller(MakeScenarioController(c, c.controller, ccfg)),
      inner(AsInputError([&] { return control::InnerLoop(ccfg.rate, ccfg.mixer, ccfg.vehicle); })),
      sensors(AsInputError(
          [&] { return physics::SensorSuite(EpisodeSensors(c), dt, c.episode.seed); })),
      bus(AsInputError([&] { return physics::ServoBus(c.sensors.encoders.bus, dt); })),
      estimator(AsInputError([&] {
        return estimator::MakeStateEstimator(c.estimator.type, ResolveEstimatorConfig(c));
      })),
      base_traj(control::MakeTrajectory(c.reference.base, "base_trajectory")),
      ee_traj(control::MakeTrajectory(c.reference.effector, "effector_trajectory")),
      arm(c.vehicle.arm.enabled),
      kin(c.vehicle.arm.geometry),
      wind(AsInputError(
          [&] { return wind::MakeWindField(ResolveWindConfig(c), dt, c.episode.seed); })),
      start(SolveStart(c)),
      vehicle(StartVehicle(c, start)),
      sim(AsInputError([&] { return physics::AerialManipulator(vehicle, wind.get()); })),
      metrics(c.episode.settle_time, dt, c.vehicle.arm.servo.velocity_limit,
              c.vehicle.arm.enabled) {
  const bool trimmed = start.mode == StartMode::kTrimmed;
  sim.SetMotorSpeeds(trimmed ? start.trim.motor_omega
                             : Eigen::Vector4d::Constant(sim.HoverOmega()));
  Sense(sim.state());
  if (trimmed) {
    // the flight computer has been flying here: its filter has converged on this state and
    // on the IMU's turn-on biases
    messages::StartState at;
    at.stamp = sim.state().t;
    at.p_WB = sim.state().p_WB;
    at.v_WB = Eigen::Vector3d::Zero();
    at.q_WB = sim.state().q_WB;
    at.gyro_bias_B = sensors.imu().gyro_bias();
    at.accel_bias_B = sensors.imu().accel_bias();
    start.estimator_started = estimator->Start(at);
  }
  p_WE_des = sim.state().p_WE;
  ticks = std::llround(c.episode.duration / dt);
  result.seed = c.episode.seed;
}

// the sensors sample the truth after a tick; the estimator takes what they delivered
void Episode::State::Sense(const physics::TruthState& s) {
  const physics::SensorSamples new_samples = sensors.Sample(s);
  if (new_samples.imu) {
    const messages::ImuSample& imu = sensors.imu().last();
    estimator->OnImu({imu.stamp, imu.specific_force_B, imu.omega_B});
  }
  if (new_samples.mocap) {
    const messages::MocapSample& mocap = sensors.mocap().last();
    messages::PoseInput pose;
    pose.stamp = mocap.stamp;
    pose.p_WB = mocap.p_WB;
    pose.q_WB = mocap.q_WB;
    pose.v_WB = mocap.v_WB;
    pose.has_velocity = true;
    estimator->OnPose(pose);
  }
}

// the reference at time t
void Episode::State::UpdateReference(double t) { ReferenceAt(t, &ref); }

void Episode::State::ReferenceAt(double t, messages::Reference* r) const {
  const control::TrajectorySample b = base_traj->Sample(t);
  const control::TrajectorySample e = ee_traj->Sample(t);
  r->p_WB = b.p;
  r->v_WB = b.v;
  r->a_WB = b.a;
  r->j_WB = b.j;
  r->yaw = b.yaw;
  r->yaw_rate = b.yaw_rate;
  r->effector_frame = config.reference.effector_frame;
  r->p_E = e.p;
  r->v_E = e.v;
  r->a_E = e.a;
}

// the observation the controller gets at tick k (the samples, the estimate, t, the motors)
void Episode::State::ObserveAt(std::int64_t tick, messages::Observation* o) const {
  sensors.Fill(o);
  o->estimate = estimator->Estimate();
  o->t = static_cast<double>(tick) * dt;
  o->motor_command = sim.state().motor_command;
}

// the desired end-effector, in W and in A, for the truth state s
void Episode::State::DesiredEffector(const physics::TruthState& s) {
  const Eigen::Matrix3d R_WB = s.q_WB.toRotationMatrix();
  const Eigen::Vector3d p_WA = s.p_WB + R_WB * config.vehicle.arm.mount_B;
  p_AE_des = ref.p_E;
  if (ref.effector_frame == messages::Reference::EffectorFrame::kWorld) {
    p_WE_des = ref.p_E;
    p_AE_des = R_WB.transpose() * (ref.p_E - p_WA);
  } else {
    p_WE_des = p_WA + R_WB * ref.p_E;
  }
}

// the scripted events of `tick`, then the live ones
void Episode::State::ApplyEvents(std::int64_t tick) {
  std::vector<Event> now;
  while (next_event < events.size() && events[next_event].tick == tick) {
    now.push_back(events[next_event++]);
  }
  if (options.live_events) {
    std::vector<Event> live;
    options.live_events(tick, &live);
    for (Event& e : live) {
      e.tick = tick;
      e.time = static_cast<double>(tick) * dt;
      e.gust.start = e.time;
      now.push_back(std::move(e));
    }
  }
  const EventTargets targets{sim, sensors, *wind, controller, ccfg};
  for (const Event& e : now) {
    ApplyEvent(e, targets);
    const AppliedEvent applied{tick, static_cast<double>(tick) * dt, RecordedText(e, dt)};
    pending_events += (pending_events.empty() ? "" : "; ") + applied.text;
    result.events.push_back(applied);
  }
}

void Episode::State::WriteRow(const physics::TruthState& s, const std::string& status) {
  telemetry->Row(
      s, {ref, p_WE_des, p_AE_des, obs.servo_q, cmd, estimator->Estimate(), inner.last().saturated},
      status, pending_events);
  pending_events.clear();
}

Episode::Episode(const ScenarioConfig& config, EpisodeOptions options)
    : s_(std::make_unique<State>(config, std::move(options))) {
  State& s = *s_;
  s.UpdateReference(0.0);
  if (s.start.mode == StartMode::kTrimmed) {
    // the controller starts at the trim, before its first Update
    const physics::TrimSolution& trim = s.start.trim;
    messages::TrimPoint& tp = s.trim_point;
    tp.t = 0.0;
    tp.p_WB = s.sim.state().p_WB;
    tp.v_WB = Eigen::Vector3d::Zero();
    tp.q_WB = trim.q_WB;
    tp.thrust = trim.thrust;
    tp.motor_omega = trim.motor_omega;
    tp.force_W = trim.aero_force_W;
    tp.torque_B = trim.external_torque_B;
    // the angles the servos report there (q_initial is the true one)
    tp.servo_q = config.vehicle.arm.q_initial - config.vehicle.arm.calibration.servo_zero;
    tp.reference = s.ref;
    s.start.controller_trimmed = s.controller->Trim(tp);
    if (const auto* plugin = dynamic_cast<const PluginController*>(s.controller.get())) {
      s.start.controller_note = plugin->trim_note();
    } else {
      s.start.controller_note = s.start.controller_trimmed
                                    ? "trimmed (" + s.controller->name() + "::Trim)"
                                    : "cold (" + s.controller->name() + " declined the trim)";
    }
  }
  s.result.start = s.start;
  if (s.options.check_only) {
    s.ended = true;
    return;
  }
  if (s.telemetry_period > 0) {
    s.telemetry = std::make_unique<TelemetryRecorder>(s.options.telemetry_path, s.kin);
  }
  s.DesiredEffector(s.sim.state());
  s.ApplyEvents(0);
  if (s.telemetry) s.WriteRow(s.sim.state(), "ok");
  if (s.options.on_tick) s.options.on_tick(s.View());
  s.ended = s.ticks <= 0;
}

Episode::~Episode() = default;

bool Episode::done() const { return s_->ended; }
std::int64_t Episode::tick() const { return s_->k; }
std::int64_t Episode::control_period() const { return s_->control_period; }

const messages::TrimPoint* Episode::trim_point() const {
  return s_->start.mode == StartMode::kTrimmed ? &s_->trim_point : nullptr;
}

bool Episode::ControlInputs(messages::Observation* observation,
                            messages::Reference* reference) const {
  const State& s = *s_;
  if (s.ended || s.k % s.control_period != 0) return false;
  *observation = s.obs;
  s.ObserveAt(s.k, observation);
  s.ReferenceAt(static_cast<double>(s.k) * s.dt, reference);
  return true;
}
TickView Episode::view() const { return s_->View(); }
const EpisodeStartRecord& Episode::start() const { return s_->start; }

// ---------------------------------------------------------------- one tick

bool Episode::Step() {
  State& e = *s_;
  if (e.ended) return false;
  const std::int64_t k = e.k;
  const double t = static_cast<double>(k) * e.dt;
  const bool control_tick = k % e.control_period == 0;
  const bool rate_tick = k % e.rate_period == 0;
  if (control_tick || rate_tick) {  // the latest samples and the estimate, for both loops
    e.sensors.Fill(&e.obs);
    e.obs.estimate = e.estimator->Estimate();
  }
  if (control_tick) {
    // the estimate the controller flies on against the truth at that time
    const physics::TruthState& now = e.sim.state();
    const messages::StateEstimate& est = e.obs.estimate;
    if (est.valid) {
      e.metrics.AddEstimate(t, est.p_WB - now.p_WB, est.v_WB - now.v_WB,
                            now.q_WB.angularDistance(est.q_WB.normalized()));
    }
    e.UpdateReference(t);
    e.ObserveAt(k, &e.obs);
    try {
      e.cmd = e.controller->Update(e.obs, e.ref);
    } catch (const ControllerFailure& ex) {
      e.Fail(EpisodeStatus::kControllerError, ex.what());
    } catch (const std::exception& ex) {
      e.Fail(EpisodeStatus::kControllerError, std::string("controller threw: ") + ex.what());
    }
    if (e.result.status == EpisodeStatus::kOk && !Finite(e.cmd)) {
      e.Fail(EpisodeStatus::kNonFinite,
             "controller returned a non-finite command at t = " + FormatShort(t) + " s");
    }
    if (e.result.status != EpisodeStatus::kOk) {
      e.ended = true;
      return false;
    }
    if (e.arm) e.bus.Submit(e.cmd.servo_velocity);
  }
  if (e.arm) {
    if (const std::optional<Eigen::Vector3d> c = e.bus.Due(k)) e.sim.SetServoVelocityCommands(*c);
  }
  if (k == 0 && e.start.mode == StartMode::kTrimmed) {
    // the shared inner loop (the bench's, whatever the controller did with the trim) holds
    // the trim's rotor torques less the first command's torque feed-forward
    e.inner.Trim(e.trim_point, e.cmd.torque_ff);
  }
  if (rate_tick) {
    const control::MixerResult& mix = e.inner.Update(e.cmd, e.obs.estimate.omega_B, e.rate_dt);
    e.sim.SetMotorCommands(mix.omega);
  }

  e.sim.Step();
  const physics::TruthState& s = e.sim.state();
  e.Sense(s);
  const double tilt = Tilt(s.q_WB);
  if (const std::optional<Termination> end =
          CheckTermination(s, tilt, e.ref.p_WB, e.config.episode, e.arm ? &e.kin : nullptr)) {
    e.Fail(end->status, end->reason);
  }

  // metrics on the truth (after the settle time)
  e.DesiredEffector(s);
  MetricSample m;
  m.t = s.t;
  if (e.metrics.Counts(s.t)) m.base_error = s.p_WB - e.base_traj->Sample(s.t).p;
  m.ee_error = s.p_WE - e.p_WE_des;
  m.tilt = tilt;
  m.motor_saturated = e.inner.last().saturated;
  m.servo_command_max = e.cmd.servo_velocity.cwiseAbs().maxCoeff();
  m.closure_error = s.closure_error;
  e.metrics.Add(m);

  if (e.options.on_tick) e.options.on_tick(e.View());
  const bool last = e.result.status != EpisodeStatus::kOk || k + 1 == e.ticks;
  if (!last) e.ApplyEvents(k + 1);
  if (e.telemetry && (((k + 1) % e.telemetry_period == 0) || last)) {
    e.WriteRow(s, e.result.status == EpisodeStatus::kOk ? "ok" : StatusName(e.result.status));
  }
  e.k = k + 1;
  e.ended = last;
  return !last;
}

EpisodeResult Episode::Finish() {
  State& s = *s_;
  s.result.metrics = s.metrics.Finish();
  if (s.telemetry) {
    if (!s.options.keep_telemetry || s.options.keep_telemetry(s.result.status)) {
      s.telemetry->Commit();
    } else {
      s.telemetry->Discard();
    }
    s.telemetry.reset();
  }
  return s.result;
}

// ---------------------------------------------------------------- the loop

EpisodeResult RunEpisode(const ScenarioConfig& config, const EpisodeOptions& options) {
  Episode episode(config, options);
  if (options.check_only) {
    EpisodeResult checked;
    checked.start = episode.start();
    return checked;
  }
  while (episode.Step()) {
  }
  return episode.Finish();
}

namespace {

EpisodeStartRecord CheckEpisodeHere(const ScenarioConfig& config, bool telemetry) {
  EpisodeOptions check;
  check.check_only = true;
  if (telemetry) check.telemetry_path = "(checked, never opened)";
  return RunEpisode(config, check).start;
}

// The start record as bytes, from the process that checked the episode to its parent
// (the same binary: each number as its bytes), and back. Every field of
// EpisodeStartRecord and physics::TrimSolution goes through here.
void PutBytes(std::string* out, const void* data, std::size_t size) {
  out->append(static_cast<const char*>(data), size);
}
void PutDoubles(std::string* out, const double* v, std::size_t n) {
  PutBytes(out, v, n * sizeof(double));
}
void PutInt(std::string* out, int v) { PutBytes(out, &v, sizeof v); }

std::string EncodeStart(const EpisodeStartRecord& s) {
  std::string out;
  PutInt(&out, static_cast<int>(s.mode));
  PutDoubles(&out, s.mean_wind_W.data(), 3);
  const physics::TrimSolution& t = s.trim;
  PutDoubles(&out, t.q_WB.coeffs().data(), 4);
  PutDoubles(&out, t.motor_omega.data(), 4);
  PutDoubles(&out, &t.thrust, 1);
  PutDoubles(&out, t.aero_force_W.data(), 3);
  PutDoubles(&out, t.external_torque_B.data(), 3);
  PutDoubles(&out, t.force_residual_W.data(), 3);
  PutDoubles(&out, t.torque_residual_B.data(), 3);
  PutDoubles(&out, &t.total_mass, 1);
  PutInt(&out, t.iterations);
  PutInt(&out, t.converged ? 1 : 0);
  PutInt(&out, s.controller_trimmed ? 1 : 0);
  PutInt(&out, s.estimator_started ? 1 : 0);
  out += s.controller_note;  // the rest
  return out;
}

class StartReader {
 public:
  explicit StartReader(const std::string& bytes) : bytes_(bytes) {}
  void Get(void* data, std::size_t size) {
    if (at_ + size > bytes_.size())
      throw std::runtime_error("the episode check's answer is cut short");
    std::memcpy(data, bytes_.data() + at_, size);
    at_ += size;
  }
  void Doubles(double* v, std::size_t n) { Get(v, n * sizeof(double)); }
  int Int() {
    int v = 0;
    Get(&v, sizeof v);
    return v;
  }
  std::string Rest() const { return bytes_.substr(at_); }

 private:
  const std::string& bytes_;
  std::size_t at_{0};
};

EpisodeStartRecord DecodeStart(const std::string& bytes) {
  StartReader in(bytes);
  EpisodeStartRecord s;
  s.mode = static_cast<StartMode>(in.Int());
  in.Doubles(s.mean_wind_W.data(), 3);
  physics::TrimSolution& t = s.trim;
  in.Doubles(t.q_WB.coeffs().data(), 4);
  in.Doubles(t.motor_omega.data(), 4);
  in.Doubles(&t.thrust, 1);
  in.Doubles(t.aero_force_W.data(), 3);
  in.Doubles(t.external_torque_B.data(), 3);
  in.Doubles(t.force_residual_W.data(), 3);
  in.Doubles(t.torque_residual_B.data(), 3);
  in.Doubles(&t.total_mass, 1);
  t.iterations = in.Int();
  t.converged = in.Int() != 0;
  s.controller_trimmed = in.Int() != 0;
  s.estimator_started = in.Int() != 0;
  s.controller_note = in.Rest();
  return s;
}

}  // namespace

EpisodeStartRecord CheckEpisode(const ScenarioConfig& config, bool telemetry) {
  if (config.controller_plugin.empty() || ProcessIsDisposable()) {
    return CheckEpisodeHere(config, telemetry);
  }
  // Building the episode runs the plug-in's code (dlopen and its constructors, dbc_create,
  // dbc_trim, dbc_destroy): in a child, as the load check (CheckPlugin) does, and held to
  // its time limit. A plug-in that passed that check may still fault here (at its second
  // call, on some process ids): the child's end is this command's message, never its own.
  const ChildEnd end = RunInChild(
      [&config, telemetry]() -> std::string {
        try {
          return "ok\n" + EncodeStart(CheckEpisodeHere(config, telemetry));
        } catch (const InputError& e) {
          return std::string("input\n") + e.what();
        } catch (const std::exception& e) {
          return std::string("error\n") + e.what();
        }
      },
      PluginLoadTimeLimit(), "db-episode-chk");
  if (!end.returned) {
    ThrowPluginProcessLost(config.controller_plugin,
                           "the process checking the episode with it (dlopen and the "
                           "library's constructors, dbc_create with the [plugin] keys, "
                           "dbc_trim, dbc_destroy)",
                           end);
  }
  const std::size_t nl = end.result.find('\n');
  const std::string kind = end.result.substr(0, nl);
  const std::string text = nl == std::string::npos ? "" : end.result.substr(nl + 1);
  if (kind == "input") throw InputError(text);
  if (kind != "ok") throw std::runtime_error(text);
  return DecodeStart(text);
}

}  // namespace deltabench::bench
