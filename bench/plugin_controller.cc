#include "bench/plugin_controller.h"

#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "bench/errors.h"
#include "bench/params.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kErrorSize = 1024;

std::string Quoted(const std::string& path) { return "'" + path + "'"; }

void Copy3(const Eigen::Vector3d& v, double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = v(i);
}

Eigen::Vector3d Vec3(const double in[3]) { return {in[0], in[1], in[2]}; }

}  // namespace

std::shared_ptr<const PluginLibrary> LoadPluginLibrary(const std::string& path,
                                                       const std::string& origin) {
  const std::string where = origin + " = " + Quoted(path);
  if (path.empty()) throw InputError(origin + ": empty plug-in path");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError(where +
                     ": no such file (expected a controller plug-in .so built against "
                     "control/plugin_abi.h)");
  }
  // an absolute path: dlopen would search the library path for a name without a slash
  const std::string absolute = fs::absolute(path, ec).lexically_normal().string();
  ::dlerror();
  void* handle = ::dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    throw InputError(where + ": cannot load the plug-in (" + std::string(why ? why : "?") + ")");
  }
  auto library = std::make_shared<PluginLibrary>();
  library->path = path;
  const auto symbol = [&](const char* name, bool required) -> void* {
    ::dlerror();
    void* s = ::dlsym(handle, name);
    if (s == nullptr && required) {
      ::dlclose(handle);
      throw InputError(where + ": the plug-in does not export " + name +
                       "() (required by control/plugin_abi.h; declare it extern \"C\")");
    }
    return s;
  };
  // converting a data pointer from dlsym to a function pointer: POSIX guarantees it works
  const auto function = [&](auto* out, const char* name, bool required) {
    void* s = symbol(name, required);
    static_assert(sizeof(s) == sizeof(*out));
    std::memcpy(out, &s, sizeof s);
  };
  function(&library->abi_version, "dbc_abi_version", true);
  function(&library->create, "dbc_create", true);
  function(&library->reset, "dbc_reset", true);
  function(&library->update, "dbc_update", true);
  function(&library->destroy, "dbc_destroy", true);
  const char* (*name_fn)() = nullptr;
  function(&name_fn, "dbc_name", false);

  const std::uint32_t version = library->abi_version();
  if (version != DELTABENCH_CONTROLLER_ABI_VERSION) {
    ::dlclose(handle);
    throw InputError(where + ": plug-in ABI version " + std::to_string(version) + ", expected " +
                     std::to_string(DELTABENCH_CONTROLLER_ABI_VERSION) +
                     " (rebuild it against this deltabench's control/plugin_abi.h)");
  }
  const char* name = name_fn != nullptr ? name_fn() : nullptr;
  library->name =
      (name != nullptr && name[0] != '\0') ? std::string(name) : fs::path(path).stem().string();
  // RTLD_NODELETE: the code stays mapped; the handle itself is not needed any more
  ::dlclose(handle);
  return library;
}

PluginController::PluginController(std::shared_ptr<const PluginLibrary> library,
                                   const std::vector<std::pair<std::string, std::string>>& config)
    : library_(std::move(library)) {
  std::vector<dbc_kv> kv;
  kv.reserve(config.size());
  for (const auto& [key, value] : config) kv.push_back({key.c_str(), value.c_str()});
  char error[kErrorSize] = {0};
  try {
    handle_ = library_->create(kv.data(), kv.size(), error, sizeof error);
  } catch (...) {
    handle_ = nullptr;
    std::snprintf(error, sizeof error, "dbc_create threw an exception across the C ABI");
  }
  if (handle_ == nullptr) {
    error[sizeof error - 1] = '\0';
    throw InputError("controller plug-in " + Quoted(library_->path) + " (" + library_->name +
                     "): dbc_create failed: " + (error[0] != '\0' ? error : "no message") +
                     " (its keys are the [plugin] section)");
  }
}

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

void ValidateControllerKeys(const ScenarioConfig& config) {
  const control::ReferenceControllerConfig& rm = config.control.reference_method;
  try {
    control::ValidateReferenceControllerConfig(rm, config.control.outer_loop_rate,
                                               "reference_method");
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("key ") + e.what() + " (`deltabench keys` lists the ranges)");
  }
  const bool plugin = config.controller == "plugin";
  if (plugin && config.controller_plugin.empty()) {
    throw InputError(
        "controller.name = plugin needs controller.plugin = PATH (or "
        "--controller-plugin PATH)");
  }
  if (!config.plugin_config.empty() && config.controller_plugin.empty()) {
    throw InputError("key 'plugin." + config.plugin_config.front().first +
                     "': [plugin] keys are for a controller plug-in, and none is given "
                     "(controller.plugin = PATH or --controller-plugin PATH)");
  }
  if (!config.controller_plugin.empty()) {
    // loads and checks the library, and lets the plug-in check its keys
    const PluginController probe(LoadPluginLibrary(config.controller_plugin), config.plugin_config);
  }
}

std::string ControllerDisplayName(const ScenarioConfig& config) {
  if (config.controller != "plugin" || config.controller_plugin.empty()) return config.controller;
  try {
    return LoadPluginLibrary(config.controller_plugin)->name;
  } catch (const InputError&) {
    return fs::path(config.controller_plugin).stem().string();
  }
}

}  // namespace deltabench::bench
