#pragma once
// The one header of a scenario plugin: a scenario compiled outside the hmco tree into a shared
// library, against the installed package (find_package(hmco); link the target hmco::plugin, never
// hmco::engine — the scenario runs inside the hmco that loads it and uses that hmco's engine).
// It gives the scenario contract (scenario.hpp), its registration (registry.hpp: the options'
// field descriptions (fields.hpp, option_groups.hpp), builders, rules, memory), its per-lane state
// declared once as a table (lane_state.hpp: allocation, kernel pointers and memory from one list), the lanes
// (lanes.hpp) and the random streams (rng.hpp). The plugin defines its
// registration function and writes, once, at namespace scope:
//
//   HMCO_PLUGIN(my_registration)   // ScenarioRegistration my_registration();
//
// `hmco --plugin lib.so`, HMCO_PLUGINS=lib.so or hmco.run(..., plugins=["lib.so"]) loads it: the
// loader checks the stamp this macro exports (plugin_abi.hpp) and only then registers the scenario,
// before anything reads the registry. DESIGN.md "Writing a scenario" walks through a whole plugin;
// examples/scenarios/reach is one.
#include "engine/rng.hpp"
#include "engine/scenarios/plugin_abi.hpp"
#include "engine/scenarios/registry.hpp"

#if !defined(HMCO_PLUGIN_VERSION)
#error "engine/scenarios/plugin.hpp: build the plugin with the CMake target hmco::plugin (find_package(hmco)); it defines HMCO_PLUGIN_VERSION"
#endif

// The plugin's stamp and registration (plugin_abi.hpp), exported under an unmangled name.
#define HMCO_PLUGIN(describe_function)                                                                  \
  extern "C" __attribute__((visibility("default"))) const ::hmco::PluginStamp hmco_plugin_stamp = {    \
      ::hmco::kPluginMagic, ::hmco::kPluginStampVersion, HMCO_PLUGIN_VERSION, ::hmco::kPluginAbi,       \
      ::hmco::kPluginLayoutHash, &describe_function}
