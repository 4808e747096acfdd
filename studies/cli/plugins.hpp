#pragma once
// Scenario plugins (engine/scenarios/plugin.hpp): shared libraries loaded into this process and
// registered before the scenario registry is first read — by `hmco --plugin PATH` (repeatable),
// the environment variable HMCO_PLUGINS (colon-separated paths) and hmco.run / hmco.Study's
// plugins= in Python. A library is registered only when its stamp (engine/scenarios/plugin_abi.hpp)
// matches this hmco's version, C++ ABI and type layout; it is never unloaded.
#include <stdexcept>
#include <string>
#include <vector>

namespace hmco::cli {

// A plugin was refused: the message starts with its path and says why (exit 2, usage).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kPluginsVariable = "HMCO_PLUGINS";

// The paths in HMCO_PLUGINS, in order (empty entries skipped); none when it is unset.
std::vector<std::string> plugins_from_environment();

// Loads and registers every path not loaded before (the same file under another name counts as
// loaded). Throws PluginError for the first that is missing, is not a loadable library, has no
// stamp, was built for another hmco version, ABI or layout, registers no usable scenario (no make,
// build, build_agent or memory) or a name already taken, or comes after the registry's first read.
void load_plugins(const std::vector<std::string>& paths);

// The files loaded so far (canonical paths), in load order.
std::vector<std::string> loaded_plugins();

}  // namespace hmco::cli
