// Libraries `hmco --plugin` must refuse (test_plugins.cpp), one per BAD_PLUGIN_<case> definition:
// no stamp, a stamp of another hmco version, C++ ABI, type layout or stamp format, a registration
// without memory, and one whose scenario takes a built-in's name.
#include "engine/scenarios/plugin.hpp"

namespace {

struct NoScenario final : hmco::Scenario {
  void start_run(int) override {}
  void start_episode(int) override {}
  void policy_changed(int) override {}
  void step(int, int) override {}
};

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
[[maybe_unused]] hmco::ScenarioRegistration describe() {
  hmco::ScenarioRegistration r;
  r.name = "bad";
  r.make = [](hmco::Lanes*) -> std::unique_ptr<hmco::Scenario> { return std::make_unique<NoScenario>(); };
  r.build = [](const hmco::ConfigValues&, hmco::CellOptions*) {};
  r.build_agent = [](const hmco::ConfigValues&, const std::string&, hmco::AgentOptions*) {};
  r.memory = [](const hmco::CellOptions&) { return hmco::ScenarioMemory{}; };
#if defined(BAD_PLUGIN_no_memory)
  r.memory = nullptr;
#elif defined(BAD_PLUGIN_taken_name)
  r.name = "seesaw";
#endif
  return r;
}
#pragma GCC diagnostic pop

}  // namespace

#define BAD_STAMP(version, abi, layout, format)                                                       \
  extern "C" __attribute__((visibility("default"))) const hmco::PluginStamp hmco_plugin_stamp = { \
      hmco::kPluginMagic, format, version, abi, layout, &describe}

#if defined(BAD_PLUGIN_no_stamp)
extern "C" __attribute__((visibility("default"))) int hmco_not_a_plugin() { return 0; }
#elif defined(BAD_PLUGIN_other_version)
BAD_STAMP("0.0.1", hmco::kPluginAbi, hmco::kPluginLayoutHash, hmco::kPluginStampVersion);
#elif defined(BAD_PLUGIN_other_abi)
BAD_STAMP(HMCO_PLUGIN_VERSION, "itanium 1002; libc++ abi 1; pointer 8; eigen align 32 static 32",
          hmco::kPluginLayoutHash, hmco::kPluginStampVersion);
#elif defined(BAD_PLUGIN_other_layout)
BAD_STAMP(HMCO_PLUGIN_VERSION, hmco::kPluginAbi, hmco::kPluginLayoutHash ^ 1, hmco::kPluginStampVersion);
#elif defined(BAD_PLUGIN_other_stamp)
BAD_STAMP(HMCO_PLUGIN_VERSION, hmco::kPluginAbi, hmco::kPluginLayoutHash, hmco::kPluginStampVersion + 1);
#else
HMCO_PLUGIN(describe);
#endif
