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

}  // namespace

PluginController::PluginController(std::shared_ptr<const PluginLibrary> library,
                                   const std::vector<std::pair<std::string, std::string>>& config)
    : library_(std::move(library)), handle_(CreatePluginInstance(*library_, config)) {}

PluginController::~PluginController() { library_->destroy(handle_); }

void PluginController::Reset() { library_->reset(handle_); }

control::Command PluginController::Update(const control::Observation& o,
                                          const control::Reference& r) {
  dbc_observation obs{};
  obs.t = o.t;
  obs.mocap_stamp = o.mocap_stamp;
  Copy3(o.p_WB, obs.p_WB);
  obs.q_WB[0] = o.q_WB.w();
  obs.q_WB[1] = o.q_WB.x();
  obs.q_WB[2] = o.q_WB.y();
  obs.q_WB[3] = o.q_WB.z();
  Copy3(o.v_WB, obs.v_WB);
  obs.imu_stamp = o.imu_stamp;
  Copy3(o.specific_force_B, obs.specific_force_B);
  Copy3(o.omega_B, obs.omega_B);
  obs.servo_stamp = o.servo_stamp;
  Copy3(o.servo_q, obs.servo_q);
  Copy3(o.servo_q_dot, obs.servo_q_dot);
  for (int i = 0; i < 4; ++i) obs.motor_command[i] = o.motor_command(i);
  if (library_->abi >= 2) {
    const estimator::StateEstimate& e = o.estimate;
    dbc_estimate& d = obs.estimate;
    d.stamp = e.stamp;
    d.valid = e.valid ? 1.0 : 0.0;
    Copy3(e.p_WB, d.p_WB);
    Copy3(e.v_WB, d.v_WB);
    d.q_WB[0] = e.q_WB.w();
    d.q_WB[1] = e.q_WB.x();
    d.q_WB[2] = e.q_WB.y();
    d.q_WB[3] = e.q_WB.z();
    Copy3(e.omega_B, d.omega_B);
    Copy3(e.accel_bias_B, d.accel_bias_B);
    Copy3(e.gyro_bias_B, d.gyro_bias_B);
    for (int i = 0; i < 15; ++i) d.covariance_diag[i] = e.covariance_diag(i);
  }

  dbc_reference ref{};
  Copy3(r.p_WB, ref.p_WB);
  Copy3(r.v_WB, ref.v_WB);
  Copy3(r.a_WB, ref.a_WB);
  Copy3(r.j_WB, ref.j_WB);
  ref.yaw = r.yaw;
  ref.yaw_rate = r.yaw_rate;
  ref.effector_frame = r.effector_frame == control::Reference::EffectorFrame::kWorld ? 1.0 : 0.0;
  Copy3(r.p_E, ref.p_E);
  Copy3(r.v_E, ref.v_E);
  Copy3(r.a_E, ref.a_E);

  dbc_command cmd{};
  char error[kErrorSize] = {0};
  int rc = 0;
  try {
    rc = library_->update(handle_, &obs, &ref, &cmd, error, sizeof error);
  } catch (...) {
    throw PluginFailure("plug-in " + library_->name +
                        ": dbc_update threw an exception across "
                        "the C ABI at t = " +
                        FormatDouble(o.t) + " s");
  }
  if (rc != 0) {
    error[sizeof error - 1] = '\0';
    throw PluginFailure("plug-in " + library_->name + ": dbc_update returned " +
                        std::to_string(rc) + " at t = " + FormatDouble(o.t) +
                        " s: " + (error[0] != '\0' ? error : "no message"));
  }
  control::Command c;
  c.thrust = cmd.thrust;
  c.body_rates = Vec3(cmd.body_rates);
  c.torque_ff = Vec3(cmd.torque_ff);
  c.servo_velocity = Vec3(cmd.servo_velocity);
  return c;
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
  try {
    return control::MakeController(name, controller_config);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

}  // namespace deltabench::bench
