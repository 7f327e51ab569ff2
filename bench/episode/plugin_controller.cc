#include "bench/episode/plugin_controller.h"

#include <cmath>
#include <cstdio>

#include "bench/io/errors.h"
#include "bench/scenario/params.h"

namespace deltabench::bench {
namespace {

constexpr std::size_t kErrorSize = 1024;

void Copy3(const Eigen::Vector3d& v, double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = v(i);
}

Eigen::Vector3d Vec3(const double in[3]) { return {in[0], in[1], in[2]}; }

void CopyQuaternion(const Eigen::Quaterniond& q, double out[4]) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

}  // namespace

PluginController::PluginController(std::shared_ptr<const PluginLibrary> library,
                                   const std::vector<std::pair<std::string, std::string>>& config)
    : library_(std::move(library)), handle_(CreatePluginInstance(*library_, config)) {}

PluginController::~PluginController() {
  library_->destroy(handle_);
  cwd_.Restore();
}

void PluginController::Reset() {
  library_->reset(handle_);
  cwd_.Restore();
}

dbc_observation AbiObservation(const messages::Observation& o, int abi) {
  dbc_observation obs{};
  obs.t = o.t;
  obs.mocap_stamp = o.mocap_stamp;
  Copy3(o.p_WB, obs.p_WB);
  CopyQuaternion(o.q_WB, obs.q_WB);
  Copy3(o.v_WB, obs.v_WB);
  obs.imu_stamp = o.imu_stamp;
  Copy3(o.specific_force_B, obs.specific_force_B);
  Copy3(o.omega_B, obs.omega_B);
  obs.servo_stamp = o.servo_stamp;
  Copy3(o.servo_q, obs.servo_q);
  Copy3(o.servo_q_dot, obs.servo_q_dot);
  for (int i = 0; i < 4; ++i) obs.motor_command[i] = o.motor_command(i);
  if (abi >= 2) {
    const messages::StateEstimate& e = o.estimate;
    dbc_estimate& d = obs.estimate;
    d.stamp = e.stamp;
    d.valid = e.valid ? 1.0 : 0.0;
    Copy3(e.p_WB, d.p_WB);
    Copy3(e.v_WB, d.v_WB);
    CopyQuaternion(e.q_WB, d.q_WB);
    Copy3(e.omega_B, d.omega_B);
    Copy3(e.accel_bias_B, d.accel_bias_B);
    Copy3(e.gyro_bias_B, d.gyro_bias_B);
    for (int i = 0; i < 15; ++i) d.covariance_diag[i] = e.covariance_diag(i);
  }
  return obs;
}

dbc_reference AbiReference(const messages::Reference& r) {
  dbc_reference ref{};
  Copy3(r.p_WB, ref.p_WB);
  Copy3(r.v_WB, ref.v_WB);
  Copy3(r.a_WB, ref.a_WB);
  Copy3(r.j_WB, ref.j_WB);
  ref.yaw = r.yaw;
  ref.yaw_rate = r.yaw_rate;
  ref.effector_frame = r.effector_frame == messages::Reference::EffectorFrame::kWorld ? 1.0 : 0.0;
  Copy3(r.p_E, ref.p_E);
  Copy3(r.v_E, ref.v_E);
  Copy3(r.a_E, ref.a_E);
  return ref;
}

messages::Command CommandFromAbi(const dbc_command& cmd) {
  messages::Command c;
  c.thrust = cmd.thrust;
  c.body_rates = Vec3(cmd.body_rates);
  c.torque_ff = Vec3(cmd.torque_ff);
  c.servo_velocity = Vec3(cmd.servo_velocity);
  return c;
}

messages::Command PluginController::Update(const messages::Observation& o,
                                           const messages::Reference& r) {
  const dbc_observation obs = AbiObservation(o, library_->abi);
  const dbc_reference ref = AbiReference(r);
  dbc_command cmd{};
  char error[kErrorSize] = {0};
  int rc = 0;
  try {
    rc = library_->update(handle_, &obs, &ref, &cmd, error, sizeof error);
  } catch (...) {
    cwd_.Restore();
    throw PluginFailure("plug-in " + library_->name +
                        ": dbc_update threw an exception across "
                        "the C ABI at t = " +
                        FormatDouble(o.t) + " s");
  }
  cwd_.Restore();
  if (rc != 0) {
    error[sizeof error - 1] = '\0';
    throw PluginFailure("plug-in " + library_->name + ": dbc_update returned " +
                        std::to_string(rc) + " at t = " + FormatDouble(o.t) +
                        " s: " + (error[0] != '\0' ? error : "no message"));
  }
  return CommandFromAbi(cmd);
}

dbc_trim_point AbiTrimPoint(const messages::TrimPoint& trim) {
  dbc_trim_point point{};
  point.t = trim.t;
  Copy3(trim.p_WB, point.p_WB);
  Copy3(trim.v_WB, point.v_WB);
  CopyQuaternion(trim.q_WB, point.q_WB);
  point.thrust = trim.thrust;
  for (int i = 0; i < 4; ++i) point.motor_omega[i] = trim.motor_omega(i);
  Copy3(trim.force_W, point.force_W);
  Copy3(trim.torque_B, point.torque_B);
  Copy3(trim.servo_q, point.servo_q);
  point.reference = AbiReference(trim.reference);
  return point;
}

bool PluginController::Trim(const messages::TrimPoint& trim) {
  trim_note_ = "the plug-in does not export dbc_trim: it starts cold";
  if (library_->trim == nullptr) return false;
  dbc_trim_point point = AbiTrimPoint(trim);
  int rc = 0;
  try {
    rc = library_->trim(handle_, &point);
  } catch (...) {
    cwd_.Restore();
    trim_note_ = "dbc_trim threw an exception across the C ABI: it starts as it was left";
    return false;
  }
  cwd_.Restore();
  trim_note_ = rc != 0 ? "dbc_trim accepted the trim" : "dbc_trim returned 0: it starts cold";
  return rc != 0;
}

std::unique_ptr<control::Controller> MakeScenarioController(
    const ScenarioConfig& config, const std::string& name,
    const control::ControllerConfig& controller_config) {
  if (name == "plugin") {
    if (config.controller_plugin.empty()) {
      throw InputError(
          "controller.name = plugin needs controller.plugin = PATH (or "
          "--controller-plugin PATH)");
    }
    return std::make_unique<PluginController>(LoadPluginLibrary(config.controller_plugin),
                                              config.plugin_config);
  }
  if (name == "external") {
    if (!config.external_controller) {
      throw InputError(
          "controller.name = external: the controller is supplied by the program that embeds "
          "the bench (a Python controller object: deltabench.run(..., controller=obj)); none "
          "is given here");
    }
    return config.external_controller->Make();
  }
  try {
    return control::MakeController(name, controller_config);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

}  // namespace deltabench::bench
