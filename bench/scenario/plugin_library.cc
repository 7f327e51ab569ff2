#include "bench/scenario/plugin_library.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>

#include "bench/io/atomic_file.h"
#include "bench/io/child_process.h"
#include "bench/io/errors.h"
#include "common/number_text.h"
#include "control/reference_controller.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kErrorSize = 1024;

std::string Quoted(const std::string& path) { return "'" + path + "'"; }

// the wall-clock limit of a plug-in's load check [s] (SetPluginLoadTimeLimit)
double g_load_time_limit_s = 60.0;

// the plug-ins checked by this process: (what the check found, the name or the message),
// by path, contents and [plugin] keys
std::map<std::string, std::pair<std::string, std::string>> g_checked;

// the check in this process: load, one instance created and destroyed; the name
std::string CheckPluginHere(const ScenarioConfig& config) {
  const std::shared_ptr<const PluginLibrary> library = LoadPluginLibrary(config.controller_plugin);
  library->destroy(CreatePluginInstance(*library, config.plugin_config));
  return library->name;
}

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
  const WorkingDirectory cwd;  // the library's constructors, dbc_abi_version, dbc_name
  ::dlerror();
  void* handle = ::dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  cwd.Restore();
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
  function(&library->trim, "dbc_trim", false);
  const char* (*name_fn)() = nullptr;
  function(&name_fn, "dbc_name", false);

  const std::uint32_t version = library->abi_version();
  cwd.Restore();
  if (version < 1 || version > DELTABENCH_CONTROLLER_ABI_VERSION) {
    ::dlclose(handle);
    throw InputError(where + ": plug-in ABI version " + std::to_string(version) +
                     ", expected 1 to " + std::to_string(DELTABENCH_CONTROLLER_ABI_VERSION) +
                     " (rebuild it against this deltabench's control/plugin_abi.h)");
  }
  library->abi = version;
  const char* name = name_fn != nullptr ? name_fn() : nullptr;
  cwd.Restore();
  library->name =
      (name != nullptr && name[0] != '\0') ? std::string(name) : fs::path(path).stem().string();
  // RTLD_NODELETE: the code stays mapped; the handle itself is not needed any more
  ::dlclose(handle);
  return library;
}

void* CreatePluginInstance(const PluginLibrary& library,
                           const std::vector<std::pair<std::string, std::string>>& config) {
  std::vector<dbc_kv> kv;
  kv.reserve(config.size());
  for (const auto& [key, value] : config) kv.push_back({key.c_str(), value.c_str()});
  char error[kErrorSize] = {0};
  void* handle = nullptr;
  const WorkingDirectory cwd;
  try {
    handle = library.create(kv.data(), kv.size(), error, sizeof error);
  } catch (...) {
    handle = nullptr;
    std::snprintf(error, sizeof error, "dbc_create threw an exception across the C ABI");
  }
  cwd.Restore();
  if (handle == nullptr) {
    error[sizeof error - 1] = '\0';
    throw InputError("controller plug-in " + Quoted(library.path) + " (" + library.name +
                     "): dbc_create failed: " + (error[0] != '\0' ? error : "no message") +
                     " (its keys are the [plugin] section)");
  }
  return handle;
}

void ValidateControllerKeys(const ScenarioConfig& config) {
  try {
    control::ValidateControllerSettings(config.control);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string(e.what()) + " (`deltabench keys` lists the ranges)");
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
  // loads and checks the library, and lets the plug-in check its keys
  if (!config.controller_plugin.empty()) (void)CheckPlugin(config);
}

void SetPluginLoadTimeLimit(double seconds) { g_load_time_limit_s = seconds; }
double PluginLoadTimeLimit() { return g_load_time_limit_s; }

void ThrowPluginProcessLost(const std::string& plugin, const std::string& what,
                            const ChildEnd& end) {
  std::string how = end.Describe();
  if (end.timed_out) {
    how = "did not finish within " + FormatShort(g_load_time_limit_s) +
          " s (--episode-timeout) and was killed";
  }
  throw std::runtime_error("controller plug-in " + Quoted(plugin) + ": " + what + " " + how +
                           "; a fault of the plug-in, nothing was written");
}

WorkingDirectory::WorkingDirectory() : fd_(::open(".", O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {}

WorkingDirectory::~WorkingDirectory() {
  if (fd_ >= 0) {
    Restore();
    ::close(fd_);
  }
}

void WorkingDirectory::Restore() const {
  if (fd_ >= 0) (void)::fchdir(fd_);
}

std::string CheckPlugin(const ScenarioConfig& config) {
  std::error_code ec;
  if (ProcessIsDisposable() || !fs::is_regular_file(config.controller_plugin, ec)) {
    // a disposable process runs the plug-in itself; a path that is no file fails before any
    // of its code would run
    return CheckPluginHere(config);
  }
  // the plug-in's code (its constructors at dlopen, dbc_abi_version, dbc_name, dbc_create,
  // dbc_destroy) runs in a child: its crash, exit or hang ends the child, not this command
  std::string key = config.controller_plugin + '\n' + FileContentHash(config.controller_plugin);
  for (const auto& [k, v] : config.plugin_config) key += '\n' + k + '=' + v;
  const auto cached = g_checked.find(key);
  if (cached == g_checked.end()) {
    const ChildEnd end = RunInChild(
        [&config]() -> std::string {
          try {
            return "ok\n" + CheckPluginHere(config);
          } catch (const InputError& e) {
            return std::string("input\n") + e.what();
          } catch (const std::exception& e) {
            return std::string("error\n") + e.what();
          }
        },
        g_load_time_limit_s, "db-plugin-load");
    if (!end.returned) {
      ThrowPluginProcessLost(config.controller_plugin,
                             "the process loading it (dlopen and the library's constructors, "
                             "dbc_abi_version, dbc_name, dbc_create with the [plugin] keys, "
                             "dbc_destroy)",
                             end);
    }
    const std::size_t nl = end.result.find('\n');
    g_checked[key] = {end.result.substr(0, nl), end.result.substr(nl + 1)};
  }
  const auto& [kind, text] = g_checked[key];
  if (kind == "input") throw InputError(text);
  if (kind != "ok") throw std::runtime_error(text);
  return text;
}

std::string ControllerDisplayName(const ScenarioConfig& config) {
  if (config.controller == "external" && config.external_controller) {
    return config.external_controller->name();
  }
  if (config.controller != "plugin" || config.controller_plugin.empty()) return config.controller;
  try {
    return CheckPlugin(config);
  } catch (const std::exception&) {
    return fs::path(config.controller_plugin).stem().string();
  }
}

}  // namespace deltabench::bench
