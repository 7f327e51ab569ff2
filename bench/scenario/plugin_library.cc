#include "bench/scenario/plugin_library.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "bench/io/errors.h"
#include "control/reference_controller.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kErrorSize = 1024;

std::string Quoted(const std::string& path) { return "'" + path + "'"; }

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
  if (version < 1 || version > DELTABENCH_CONTROLLER_ABI_VERSION) {
    ::dlclose(handle);
    throw InputError(where + ": plug-in ABI version " + std::to_string(version) +
                     ", expected 1 to " + std::to_string(DELTABENCH_CONTROLLER_ABI_VERSION) +
                     " (rebuild it against this deltabench's control/plugin_abi.h)");
  }
  library->abi = version;
  const char* name = name_fn != nullptr ? name_fn() : nullptr;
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
  try {
    handle = library.create(kv.data(), kv.size(), error, sizeof error);
  } catch (...) {
    handle = nullptr;
    std::snprintf(error, sizeof error, "dbc_create threw an exception across the C ABI");
  }
  if (handle == nullptr) {
    error[sizeof error - 1] = '\0';
    throw InputError("controller plug-in " + Quoted(library.path) + " (" + library.name +
                     "): dbc_create failed: " + (error[0] != '\0' ? error : "no message") +
                     " (its keys are the [plugin] section)");
  }
  return handle;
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
    const std::shared_ptr<const PluginLibrary> library = LoadPluginLibrary(config.controller_plugin);
    library->destroy(CreatePluginInstance(*library, config.plugin_config));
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
