# hmco_engine: the simulation library. No file I/O, no CLI. Its process-wide state is set once and
# read-only after: the instruction-set level (isa.hpp: the best the CPU has, or HMCO_ISA) and the
# scenario registry (scenarios/registry.hpp); everything else is passed in.
file(GLOB_RECURSE HMCO_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# A scenario's summary (scenarios/<name>/<name>_summary.cpp) reads result files: it belongs to
# hmco_summary (analysis/summary/CMakeLists.txt), not to the engine.
list(FILTER HMCO_ENGINE_SOURCES EXCLUDE REGEX "/scenarios/[^/]+/[^/]+_summary\\.cpp$")
# The pre-parse size/depth scan of TOML text (toml_limits.hpp) is a library of its own, beside the
# limits it enforces (limits.hpp): the config layer and the summary (the config stored in a result
# file) both parse TOML, and neither depends on the other.
list(REMOVE_ITEM HMCO_ENGINE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/toml_limits.cpp)
add_library(hmco_toml_limits STATIC ${CMAKE_CURRENT_SOURCE_DIR}/toml_limits.cpp)
target_include_directories(hmco_toml_limits PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
add_library(hmco_engine STATIC ${HMCO_ENGINE_SOURCES})
target_include_directories(hmco_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/hmco>)
target_link_libraries(hmco_engine PUBLIC Eigen3::Eigen TBB::tbb)

# hmco_plugin (installed as hmco::plugin): what a scenario plugin compiles with
# (engine/scenarios/plugin.hpp) — the engine's headers, Eigen, hmco's version for the plugin's stamp
# and this build's compile options (the floating-point flags and -march of the built-ins). No
# library: a plugin runs on the engine of the hmco that loads it.
get_property(hmco_compile_options DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY COMPILE_OPTIONS)
add_library(hmco_plugin INTERFACE)
target_include_directories(hmco_plugin INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/hmco>)
target_link_libraries(hmco_plugin INTERFACE Eigen3::Eigen)
target_compile_features(hmco_plugin INTERFACE cxx_std_20)
target_compile_definitions(hmco_plugin INTERFACE HMCO_PLUGIN_VERSION="${PROJECT_VERSION}")
target_compile_options(hmco_plugin INTERFACE ${hmco_compile_options})

# The joystick step kernel's passes are long floating-point chains (log, sincos, Philox rounds);
# GCC's first scheduling pass (off by default on x86) interleaves their independent operations:
# measured 5.2 -> 4.9 ns per lane-step at AVX-512, 10.3 -> 9.8 at AVX2 (2-core AMD EPYC). It
# reorders, never changes, operations: the same bits.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/scenarios/joystick/joystick_step_kernel.cpp
                            PROPERTIES COMPILE_OPTIONS -fschedule-insns)
