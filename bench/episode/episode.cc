#include "bench/episode/episode.h"

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "bench/io/csv.h"
#include "bench/io/errors.h"
#include "bench/scenario/params.h"
#include "bench/episode/plugin_controller.h"
#include "bench/episode/running_stats.h"
#include "control/delta_kinematics.h"
#include "control/inner_loop.h"
#include "control/trajectory.h"
#include "physics/aerial_manipulator.h"
#include "physics/sensors.h"
#include "wind/discrete_gust.h"
#include "wind/mean_wind.h"
#include "common/random_stream.h"
#include "wind/wind_factory.h"
#include "wind/wind_field.h"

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

double Tilt(const Eigen::Quaterniond& q_WB) {
  const double c = (q_WB * Eigen::Vector3d::UnitZ()).z();
  return std::acos(std::clamp(c, -1.0, 1.0));
}

bool Finite(const control::Command& c) {
  return std::isfinite(c.thrust) && c.body_rates.allFinite() && c.torque_ff.allFinite() &&
         c.servo_velocity.allFinite();
}

bool Finite(const physics::TruthState& s) {
  return s.p_WB.allFinite() && s.v_WB.allFinite() && s.q_WB.coeffs().allFinite() &&
         s.omega_B.allFinite() && s.p_WE.allFinite();
}

std::vector<std::string> TelemetryColumns() {
  std::vector<std::string> c = {"t[s]"};
  auto add3 = [&c](const std::string& name, const std::string& unit) {
    for (const char* axis : {"x", "y", "z"}) c.push_back(name + "." + axis + "[" + unit + "]");
  };
  add3("p_WB", "m");
  for (const char* q : {"w", "x", "y", "z"}) c.push_back(std::string("q_WB.") + q + "[-]");
  add3("v_WB", "m/s");
  add3("omega_B", "rad/s");
  add3("p_ref", "m");
  add3("v_ref", "m/s");
  add3("p_WE", "m");
  add3("p_WE_des", "m");
  for (int i = 0; i < 3; ++i) c.push_back("q_cmd." + std::to_string(i) + "[rad]");
  for (int i = 0; i < 3; ++i) c.push_back("q_meas." + std::to_string(i) + "[rad]");
  for (int i = 0; i < 3; ++i) c.push_back("q_dot_cmd." + std::to_string(i) + "[rad/s]");
  for (int i = 0; i < 4; ++i) c.push_back("omega_motor." + std::to_string(i) + "[rad/s]");
  c.push_back("thrust_cmd[N]");
  add3("rates_cmd", "rad/s");
  add3("wind_W", "m/s");
  add3("aero_force_W", "N");
  c.push_back("motor_saturated[-]");
  c.push_back("status");
  c.push_back("event");
  return c;
}

}  // namespace

std::string StatusName(EpisodeStatus status) {
  switch (status) {
    case EpisodeStatus::kOk: return "ok";
    case EpisodeStatus::kNonFinite: return "non_finite";
    case EpisodeStatus::kFlipped: return "flipped";
    case EpisodeStatus::kGroundContact: return "ground_contact";
    case EpisodeStatus::kPositionBound: return "position_bound";
    case EpisodeStatus::kSpeedBound: return "speed_bound";
    case EpisodeStatus::kServoSingularity: return "servo_singularity";
    case EpisodeStatus::kControllerError: return "controller_error";
  }
  return "unknown";
}

std::vector<std::pair<std::string, double>> MetricList(const EpisodeMetrics& m) {
  return {{"base_rmse", m.base_rmse},
          {"base_max_error", m.base_max_error},
          {"ee_rmse", m.ee_rmse},
          {"ee_std", m.ee_std},
          {"ee_max_error", m.ee_max_error},
          {"max_tilt", m.max_tilt},
          {"motor_saturation_time", m.motor_saturation_time},
          {"servo_saturation_time", m.servo_saturation_time},
          {"closure_error_max", m.closure_error_max},
          {"duration", m.duration}};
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
  b.arm_geometry = v.arm.geometry;
  b.arm_mount_B = v.arm.mount_B;
  return c;
}

namespace {

[[noreturn]] void EventFail(const Event& e, const std::string& why) {
  throw InputError(e.origin + ": event '" + e.text + "': " + why);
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

}  // namespace

void CheckEpisode(const ScenarioConfig& config, bool telemetry) {
  EpisodeOptions check;
  check.check_only = true;
  if (telemetry) check.telemetry_path = "(checked, never opened)";
  (void)RunEpisode(config, check);
}

EpisodeResult RunEpisode(const ScenarioConfig& config, const EpisodeOptions& options) {
  const double dt = config.vehicle.world.dt;
  control::ControllerConfig ccfg = ResolveControllerConfig(config);
  const std::vector<Event> events = ResolveEvents(config);
  if (config.vehicle.payload.mass > 0.0) {
    try {
      physics::AerialManipulator::CheckPayload(config.vehicle.payload, dt);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  CheckBeliefSupport(config, ccfg, events);
  const std::int64_t control_period =
      PeriodTicks(ccfg.outer_loop_rate, dt, "controller.outer_loop_rate");
  const std::int64_t rate_period = PeriodTicks(ccfg.rate.rate, dt, "rate_loop.rate");
  const std::int64_t telemetry_period =
      options.telemetry_path.empty() ? 0 : PeriodTicks(config.episode.telemetry_rate, dt, "episode.telemetry_rate");
  const double rate_dt = static_cast<double>(rate_period) * dt;

  physics::SensorConfig scfg = config.sensors;
  scfg.imu.gravity = config.vehicle.world.gravity;
  if (scfg.ideal) scfg = physics::Noiseless(scfg);

  std::unique_ptr<control::Controller> controller;
  std::optional<control::InnerLoop> inner;
  std::optional<physics::SensorSuite> sensors;
  controller = MakeScenarioController(config, config.controller, ccfg);
  try {
    inner.emplace(ccfg.rate, ccfg.mixer, ccfg.vehicle);
    sensors.emplace(scfg, dt, config.episode.seed);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const std::unique_ptr<control::Trajectory> base_traj =
      control::MakeTrajectory(config.reference.base, "base_trajectory");
  const std::unique_ptr<control::Trajectory> ee_traj =
      control::MakeTrajectory(config.reference.effector, "effector_trajectory");
  const bool arm = config.vehicle.arm.enabled;
  const control::DeltaKinematics kin(config.vehicle.arm.geometry);

  std::unique_ptr<wind::CompositeWind> wind;
  const wind::WindConfig wind_config = ResolveWindConfig(config);
  try {
    wind = wind::MakeWindField(wind_config, dt, config.episode.seed);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  physics::AerialManipulator sim(config.vehicle, wind.get());
  sim.SetMotorSpeeds(Eigen::Vector4d::Constant(sim.HoverOmega()));
  sensors->Sample(sim.state());
  if (options.check_only) return EpisodeResult{};

  std::unique_ptr<CsvWriter> telemetry;
  if (telemetry_period > 0) telemetry = std::make_unique<CsvWriter>(options.telemetry_path, TelemetryColumns());

  EpisodeResult result;
  result.seed = config.episode.seed;
  RunningStats base_err, ee_err;
  EpisodeMetrics& m = result.metrics;

  control::Observation obs;
  control::Reference ref;
  control::Command cmd;
  Eigen::Vector3d p_WE_des = sim.state().p_WE;
  // the desired end-effector in A; its joint angles (telemetry q_cmd) are solved only for
  // the rows written
  Eigen::Vector3d p_AE_des = Eigen::Vector3d::Zero();
  const double servo_limit = config.vehicle.arm.servo.velocity_limit;
  const std::int64_t ticks = std::llround(config.episode.duration / dt);

  auto fail = [&result](EpisodeStatus s, std::string why) {
    result.status = s;
    result.reason = std::move(why);
  };

  // reference and desired end-effector world position for the truth state at time t
  auto update_reference = [&](double t) {
    const control::TrajectorySample b = base_traj->Sample(t);
    const control::TrajectorySample e = ee_traj->Sample(t);
    ref.p_WB = b.p;
    ref.v_WB = b.v;
    ref.a_WB = b.a;
    ref.j_WB = b.j;
    ref.yaw = b.yaw;
    ref.yaw_rate = b.yaw_rate;
    ref.effector_frame = config.reference.effector_frame;
    ref.p_E = e.p;
    ref.v_E = e.v;
    ref.a_E = e.a;
  };
  auto desired_effector = [&](const physics::TruthState& s) {
    const Eigen::Matrix3d R_WB = s.q_WB.toRotationMatrix();
    const Eigen::Vector3d p_WA = s.p_WB + R_WB * config.vehicle.arm.mount_B;
    p_AE_des = ref.p_E;
    if (ref.effector_frame == control::Reference::EffectorFrame::kWorld) {
      p_WE_des = ref.p_E;
      p_AE_des = R_WB.transpose() * (ref.p_E - p_WA);
    } else {
      p_WE_des = p_WA + R_WB * ref.p_E;
    }
  };
  // timed events: scripted ones from `events`, live ones from options.live_events
  std::size_t next_event = 0;
  std::string pending_events;  // applied since the last telemetry row
  wind::MeanWindConfig mean_wind = wind_config.mean;
  const auto set_belief = [&](const Event& e, double mass) {
    ccfg.vehicle.payload_mass = mass;
    if (!controller->SetPayloadBelief(mass)) {
      EventFail(e, "controller '" + controller->name() + "' does not take payload belief updates");
    }
  };
  const auto apply_event = [&](const Event& e) {
    switch (e.kind) {
      case EventKind::kPayloadRelease:
        if (!sim.payload_attached()) EventFail(e, "no payload is attached (nothing to release)");
        sim.ReleasePayload();
        if (e.update_belief) set_belief(e, 0.0);
        break;
      case EventKind::kPayloadAttach:
        if (sim.payload_attached()) EventFail(e, "a payload is already attached");
        try {
          sim.AttachPayload(e.payload);
        } catch (const std::exception& ex) {
          EventFail(e, ex.what());
        }
        if (e.update_belief) set_belief(e, e.payload.mass);
        break;
      case EventKind::kPayloadBelief:
        set_belief(e, e.value);
        break;
      case EventKind::kWindMeanSpeed:
      case EventKind::kWindDirection: {
        if (e.kind == EventKind::kWindMeanSpeed) {
          mean_wind.speed = e.value;
        } else {
          mean_wind.direction_deg = e.value;
        }
        auto* mean = dynamic_cast<wind::MeanWind*>(wind->Find("mean"));
        if (mean != nullptr) {
          mean->set_speed(mean_wind.speed);
          mean->set_direction_deg(mean_wind.direction_deg);
        } else if (mean_wind.speed > 0.0) {
          wind->Add("mean", std::make_unique<wind::MeanWind>(mean_wind));
        }
        break;
      }
      case EventKind::kWindGust: {
        auto* gusts = dynamic_cast<wind::DiscreteGust*>(wind->Find("gusts"));
        if (gusts == nullptr) {
          // no gusts configured: an empty gust field (no random gusts, draws nothing)
          auto added = std::make_unique<wind::DiscreteGust>(
              wind::GustConfig{}, wind_config.mean.direction_deg,
              RandomStream(config.episode.seed, streams::kWind).Derive(wind::wind_streams::kGusts));
          gusts = added.get();
          wind->Add("gusts", std::move(added));
        }
        gusts->AddScheduled(e.gust);
        break;
      }
      case EventKind::kControllerSwitch:
        try {
          controller = control::MakeController(e.controller, ccfg);
        } catch (const std::invalid_argument& ex) {
          EventFail(e, ex.what());
        }
        break;
    }
  };
  const auto apply_events = [&](std::int64_t k) {
    std::vector<Event> now;
    while (next_event < events.size() && events[next_event].tick == k) {
      now.push_back(events[next_event++]);
    }
    if (options.live_events) {
      std::vector<Event> live;
      options.live_events(k, &live);
      for (Event& e : live) {
        e.tick = k;
        e.time = static_cast<double>(k) * dt;
        e.gust.start = e.time;
        now.push_back(std::move(e));
      }
    }
    for (const Event& e : now) {
      apply_event(e);
      const AppliedEvent applied{k, static_cast<double>(k) * dt, RecordedText(e, dt)};
      pending_events += (pending_events.empty() ? "" : "; ") + applied.text;
      result.events.push_back(applied);
    }
  };

  auto write_row = [&](const physics::TruthState& s, const std::string& status) {
    CsvWriter& w = *telemetry;
    auto add3 = [&w](const Eigen::Vector3d& v) {
      w.Add(v.x());
      w.Add(v.y());
      w.Add(v.z());
    };
    w.Add(s.t);
    add3(s.p_WB);
    w.Add(s.q_WB.w());
    w.Add(s.q_WB.x());
    w.Add(s.q_WB.y());
    w.Add(s.q_WB.z());
    add3(s.v_WB);
    add3(s.omega_B);
    add3(ref.p_WB);
    add3(ref.v_WB);
    add3(s.p_WE);
    add3(p_WE_des);
    const auto q_cmd = kin.TryInverse(p_AE_des);
    add3(q_cmd ? *q_cmd : Eigen::Vector3d::Constant(std::nan("")));
    add3(obs.servo_q);
    add3(cmd.servo_velocity);
    for (int i = 0; i < 4; ++i) w.Add(s.motor_omega(i));
    w.Add(cmd.thrust);
    add3(cmd.body_rates);
    add3(s.wind_W);
    add3(s.aero_force_W);
    w.Add(inner->last().saturated ? 1.0 : 0.0);
    w.AddText(status);
    w.AddText(pending_events);
    pending_events.clear();
    w.EndRow();
  };

  update_reference(0.0);
  desired_effector(sim.state());
  apply_events(0);
  if (telemetry) write_row(sim.state(), "ok");
  if (options.on_tick) options.on_tick(TickView{sim, ref, p_WE_des});

  for (std::int64_t k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * dt;
    const bool control_tick = k % control_period == 0;
    const bool rate_tick = k % rate_period == 0;
    if (control_tick || rate_tick) sensors->Fill(&obs);  // the latest samples, for both loops
    if (control_tick) {
      update_reference(t);
      obs.t = t;
      obs.motor_command = sim.state().motor_command;
      try {
        cmd = controller->Update(obs, ref);
      } catch (const PluginFailure& e) {
        fail(EpisodeStatus::kControllerError, e.what());
        break;
      } catch (const std::exception& e) {
        fail(EpisodeStatus::kControllerError, std::string("controller threw: ") + e.what());
        break;
      }
      if (!Finite(cmd)) {
        fail(EpisodeStatus::kNonFinite, "controller returned a non-finite command at t = " +
                                            FormatDouble(t) + " s");
        break;
      }
      if (arm) sim.SetServoVelocityCommands(cmd.servo_velocity);
    }
    if (rate_tick) {
      const control::MixerResult& mix = inner->Update(cmd, obs.omega_B, rate_dt);
      sim.SetMotorCommands(mix.omega);
    }

    sim.Step();
    const physics::TruthState& s = sim.state();
    sensors->Sample(s);
    const double tilt = Tilt(s.q_WB);

    // termination checks on the truth
    if (!Finite(s)) {
      fail(EpisodeStatus::kNonFinite, "state became non-finite at t = " + FormatDouble(s.t) + " s");
    } else if (tilt > config.episode.max_tilt) {
      fail(EpisodeStatus::kFlipped, "tilt " + FormatDouble(tilt) + " rad > episode.max_tilt at t = " +
                                        FormatDouble(s.t) + " s");
    } else if (s.ground_contact) {
      fail(EpisodeStatus::kGroundContact, "vehicle touched the ground at t = " + FormatDouble(s.t) + " s");
    } else if ((s.p_WB - ref.p_WB).norm() > config.episode.max_position_error) {
      fail(EpisodeStatus::kPositionBound, "base error " + FormatDouble((s.p_WB - ref.p_WB).norm()) +
                                              " m > episode.max_position_error at t = " +
                                              FormatDouble(s.t) + " s");
    } else if (s.v_WB.norm() > config.episode.max_speed) {
      fail(EpisodeStatus::kSpeedBound, "base speed " + FormatDouble(s.v_WB.norm()) +
                                           " m/s > episode.max_speed at t = " + FormatDouble(s.t) + " s");
    } else if (arm && !kin.TryJacobian(s.servo_q)) {
      fail(EpisodeStatus::kServoSingularity,
           "linkage singular or outside the joint range at t = " + FormatDouble(s.t) + " s");
    }

    // metrics on the truth, after the settle time
    desired_effector(s);
    if (s.t >= config.episode.settle_time - 1e-12) {
      const Eigen::Vector3d b = base_traj->Sample(s.t).p;
      base_err.Add((s.p_WB - b).norm());
      if (arm) ee_err.Add((s.p_WE - p_WE_des).norm());
      m.max_tilt = std::max(m.max_tilt, tilt);
      if (inner->last().saturated) m.motor_saturation_time += dt;
      if (arm && cmd.servo_velocity.cwiseAbs().maxCoeff() >= servo_limit * (1.0 - 1e-9)) {
        m.servo_saturation_time += dt;
      }
    }
    m.closure_error_max = std::max(m.closure_error_max, s.closure_error);
    m.duration = s.t;

    if (options.on_tick) options.on_tick(TickView{sim, ref, p_WE_des});
    const bool last = result.status != EpisodeStatus::kOk || k + 1 == ticks;
    if (!last) apply_events(k + 1);
    if (telemetry && (((k + 1) % telemetry_period == 0) || last)) {
      write_row(s, result.status == EpisodeStatus::kOk ? "ok" : StatusName(result.status));
    }
    if (result.status != EpisodeStatus::kOk) break;
  }

  m.base_rmse = base_err.rms();
  m.base_max_error = base_err.max();
  m.ee_rmse = ee_err.rms();
  m.ee_std = ee_err.stddev();
  m.ee_max_error = ee_err.max();
  if (telemetry) telemetry->Flush();
  return result;
}

}  // namespace deltabench::bench
