#pragma once
// The stamp a scenario plugin carries (engine/scenarios/plugin.hpp writes it, the loader
// studies/cli/plugins.cpp checks it before calling anything in the library). A plugin shares
// hmco's C++ types — the registration, Lanes, CellOptions, std::vector, Eigen arrays — so it works
// only when built from the same headers with a compatible compiler and library; the stamp says
// what it was built with:
//   hmco_version  the hmco release whose installed headers it was compiled against (VERSION);
//   abi           the C++ ABI of the compiler and standard library, and Eigen's alignment (which
//                 -march changes: an array allocated on one side is freed on the other);
//   layout_hash   sizes and offsets of the types a plugin shares with hmco, computed in both, so
//                 headers edited without a new version are caught too.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "engine/lanes.hpp"
#include "engine/scenarios/registry.hpp"

namespace hmco {

inline constexpr std::uint32_t kPluginMagic = 0x4f434d48;  // "HMCO" in memory order
inline constexpr std::uint32_t kPluginStampVersion = 1;    // the layout of PluginStamp

// The plugin's exported `extern "C" const hmco::PluginStamp hmco_plugin_stamp`. Its first two
// fields never move, so a loader reads them safely from a library of any other version.
struct PluginStamp {
  std::uint32_t magic;              // kPluginMagic
  std::uint32_t stamp_version;      // kPluginStampVersion
  const char* hmco_version;
  const char* abi;
  std::uint64_t layout_hash;
  ScenarioRegistration (*describe)();  // the plugin's registration; called only once the stamp matches
};
inline constexpr const char* kPluginStampSymbol = "hmco_plugin_stamp";

#define HMCO_PLUGIN_STR2(x) #x
#define HMCO_PLUGIN_STR(x) HMCO_PLUGIN_STR2(x)
#if defined(_LIBCPP_VERSION)
#define HMCO_PLUGIN_STDLIB "libc++ abi " HMCO_PLUGIN_STR(_LIBCPP_ABI_VERSION)
#elif defined(__GLIBCXX__)
#define HMCO_PLUGIN_STDLIB "libstdc++ cxx11-abi " HMCO_PLUGIN_STR(_GLIBCXX_USE_CXX11_ABI)
#else
#define HMCO_PLUGIN_STDLIB "unknown standard library"
#endif
#if defined(_GLIBCXX_DEBUG)
#define HMCO_PLUGIN_DEBUG_CONTAINERS " debug-containers"
#else
#define HMCO_PLUGIN_DEBUG_CONTAINERS ""
#endif
inline constexpr const char* kPluginAbi =
    "itanium " HMCO_PLUGIN_STR(__GXX_ABI_VERSION) "; " HMCO_PLUGIN_STDLIB HMCO_PLUGIN_DEBUG_CONTAINERS
    "; pointer " HMCO_PLUGIN_STR(__SIZEOF_POINTER__) "; eigen align " HMCO_PLUGIN_STR(EIGEN_MAX_ALIGN_BYTES)
    " static " HMCO_PLUGIN_STR(EIGEN_MAX_STATIC_ALIGN_BYTES);

namespace plugin_detail {

constexpr std::uint64_t mix(std::uint64_t h, std::uint64_t v) {  // FNV-1a over the 8 bytes of v
  for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xff)) * 0x100000001b3ULL;
  return h;
}

// offsetof of standard-library members is conditionally supported; GCC and Clang support it for
// classes without virtual bases, which is all of these.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Winvalid-offsetof"
#define HMCO_PLUGIN_TYPE(T) sizeof(T), alignof(T)
#define HMCO_PLUGIN_FIELD(T, f) offsetof(T, f)
constexpr std::uint64_t layout_hash() {
  const std::uint64_t parts[] = {
      HMCO_PLUGIN_TYPE(ScenarioRegistration),
      HMCO_PLUGIN_FIELD(ScenarioRegistration, name), HMCO_PLUGIN_FIELD(ScenarioRegistration, reference),
      HMCO_PLUGIN_FIELD(ScenarioRegistration, make), HMCO_PLUGIN_FIELD(ScenarioRegistration, outputs),
      HMCO_PLUGIN_FIELD(ScenarioRegistration, check), HMCO_PLUGIN_FIELD(ScenarioRegistration, options),
      HMCO_PLUGIN_FIELD(ScenarioRegistration, defaults), HMCO_PLUGIN_FIELD(ScenarioRegistration, build),
      HMCO_PLUGIN_FIELD(ScenarioRegistration, build_agent), HMCO_PLUGIN_FIELD(ScenarioRegistration, check_config),
      HMCO_PLUGIN_FIELD(ScenarioRegistration, derive_defaults), HMCO_PLUGIN_FIELD(ScenarioRegistration, memory),
      HMCO_PLUGIN_FIELD(ScenarioRegistration, preferred_lanes),
      HMCO_PLUGIN_TYPE(OptionsGroup), HMCO_PLUGIN_TYPE(Field), HMCO_PLUGIN_TYPE(FieldDoc),
      HMCO_PLUGIN_TYPE(FieldValue), HMCO_PLUGIN_TYPE(EnumChoice), HMCO_PLUGIN_TYPE(ScenarioMemory), HMCO_PLUGIN_TYPE(LaneAllocation),
      HMCO_PLUGIN_TYPE(LaneState), HMCO_PLUGIN_TYPE(LaneArray<double>), HMCO_PLUGIN_TYPE(RunOutput),
      HMCO_PLUGIN_TYPE(Scenario), HMCO_PLUGIN_TYPE(Lanes), HMCO_PLUGIN_TYPE(AgentLanes),
      HMCO_PLUGIN_TYPE(CellOptions), HMCO_PLUGIN_TYPE(AgentOptions), HMCO_PLUGIN_TYPE(LearningOptions),
      HMCO_PLUGIN_TYPE(AnyOptions), HMCO_PLUGIN_TYPE(OptionViolation), HMCO_PLUGIN_TYPE(Interval),
      HMCO_PLUGIN_TYPE(RunRecord), HMCO_PLUGIN_TYPE(Study), HMCO_PLUGIN_TYPE(Eigen::ArrayXd),
      HMCO_PLUGIN_TYPE(RowArray),
  };
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::uint64_t v : parts) h = mix(h, v);
  return h;
}
#undef HMCO_PLUGIN_TYPE
#undef HMCO_PLUGIN_FIELD
#pragma GCC diagnostic pop

}  // namespace plugin_detail

inline constexpr std::uint64_t kPluginLayoutHash = plugin_detail::layout_hash();

}  // namespace hmco
