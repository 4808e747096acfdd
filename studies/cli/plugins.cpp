#include "studies/cli/plugins.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "engine/scenarios/plugin_abi.hpp"

namespace hmco::cli {
namespace {

std::mutex g_mutex;
std::vector<std::string> g_loaded;  // canonical paths, load order

[[noreturn]] void refuse(const std::string& path, const std::string& why) { throw PluginError(path + ": " + why); }

// A library dlopen'ed with RTLD_LOCAL resolves its undefined symbols in the global scope: the
// program's own (exported: studies/cli/CMakeLists.txt) or, inside Python, those of hmco._core once
// it is made global here. Best effort: a program's own image is global already.
void make_this_image_global() {
  static const bool done = [] {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&plugins_from_environment), &info) != 0 && info.dli_fname != nullptr)
      dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL);
    return true;
  }();
  (void)done;
}

// The stamp's fields against this hmco's, the first mismatch in words ("" = it matches).
std::string stamp_problem(const PluginStamp& s) {
  if (s.magic != kPluginMagic) return "its hmco_plugin_stamp is not an hmco plugin stamp";
  if (s.stamp_version != kPluginStampVersion)
    return "it was built for another hmco (plugin stamp version " + std::to_string(s.stamp_version) +
           ", this hmco reads version " + std::to_string(kPluginStampVersion) + "): rebuild it against this hmco";
  if (s.hmco_version == nullptr || std::strcmp(s.hmco_version, HMCO_VERSION) != 0)
    return std::string("it was built for hmco ") + (s.hmco_version ? s.hmco_version : "?") + ", this is hmco " +
           HMCO_VERSION + ": rebuild it against this hmco's installed package";
  if (s.abi == nullptr || std::strcmp(s.abi, kPluginAbi) != 0)
    return std::string("it was built with another C++ ABI (") + (s.abi ? s.abi : "?") + "; this hmco: " + kPluginAbi +
           "): build it with the compiler, standard library and -march of this hmco";
  if (s.layout_hash != kPluginLayoutHash)
    return "it was built against other hmco headers (type layout " + std::to_string(s.layout_hash) + ", this hmco " +
           std::to_string(kPluginLayoutHash) + "): rebuild it against this hmco's installed package";
  if (s.describe == nullptr) return "its stamp names no registration function";
  return "";
}

// What the registration lacks for the engine, the config layer or `hmco plan` ("" = nothing).
std::string registration_problem(const ScenarioRegistration& r) {
  if (!r.make) return "its registration has no make (the scenario over a block of lanes)";
  if (!r.build) return "its registration has no build (config → CellOptions)";
  if (!r.build_agent) return "its registration has no build_agent (config → an agent's parameters)";
  if (!r.memory) return "its registration has no memory (the heap its scenario allocates, for hmco plan)";
  return "";
}

void load_one(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) refuse(path, "no such plugin file");
  if (!std::filesystem::is_regular_file(path, ec)) refuse(path, "not a file (a plugin is a shared library)");
  const std::string canonical = std::filesystem::canonical(path, ec).string();
  if (ec) refuse(path, "cannot resolve the path: " + ec.message());
  for (const std::string& done : g_loaded)
    if (done == canonical) return;
  make_this_image_global();
  void* library = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* why = dlerror();
    refuse(path, std::string("cannot be loaded as a plugin: ") + (why ? why : "dlopen failed"));
  }
  dlerror();
  const auto* stamp = static_cast<const PluginStamp*>(dlsym(library, kPluginStampSymbol));
  if (stamp == nullptr)
    refuse(path, std::string("not an hmco plugin: the library defines no ") + kPluginStampSymbol +
                     " (a plugin ends with HMCO_PLUGIN(its_registration); engine/scenarios/plugin.hpp)");
  if (const std::string why = stamp_problem(*stamp); !why.empty()) refuse(path, why);
  if (const std::string why = registration_problem(stamp->describe()); !why.empty()) refuse(path, why);
  ScenarioKind kind{};
  if (const std::string why = try_register_scenario(stamp->describe, &kind); !why.empty())
    refuse(path, "cannot register its scenario: " + why +
                     (why.find("already been read") != std::string::npos
                          ? " (load plugins first: --plugin, HMCO_PLUGINS, or plugins= on the first hmco.Study or "
                            "hmco.run of a Python process)"
                          : ""));
  g_loaded.push_back(canonical);  // the library stays loaded for the life of the process
}

}  // namespace

std::vector<std::string> plugins_from_environment() {
  std::vector<std::string> out;
  const char* value = std::getenv(kPluginsVariable);
  if (value == nullptr) return out;
  const std::string list(value);
  for (std::size_t start = 0; start <= list.size();) {
    const std::size_t end = std::min(list.find(':', start), list.size());
    if (end > start) out.push_back(list.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

void load_plugins(const std::vector<std::string>& paths) {
  const std::lock_guard<std::mutex> lock(g_mutex);
  for (const std::string& path : paths) load_one(path);
}

std::vector<std::string> loaded_plugins() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  return g_loaded;
}

}  // namespace hmco::cli
