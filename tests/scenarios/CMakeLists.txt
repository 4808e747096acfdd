# Scenarios registered from outside the engine: each one's files plus its registration, and its tests.
# The bandit linked into test programs (registered at static initialisation, bandit_linked.cpp),
# compiled once for the three binaries that link it (here and tests/cli).
add_library(hmco_bandit_linked OBJECT gaussian_bandit.cpp bandit_linked.cpp)
target_include_directories(hmco_bandit_linked PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_bandit_linked PUBLIC hmco_plugin hmco_config)
hmco_add_gtest(test_scenarios SOURCES test_gaussian_bandit.cpp $<TARGET_OBJECTS:hmco_bandit_linked> LIBS hmco_config)
target_include_directories(test_scenarios PRIVATE ${PROJECT_SOURCE_DIR})

# The same bandit as a scenario plugin, built as a plugin from outside the tree would be: against
# hmco_plugin only (hmco::plugin when installed), its engine symbols resolved in the program that loads it.
add_library(hmco_bandit MODULE gaussian_bandit.cpp bandit_plugin.cpp)
target_link_libraries(hmco_bandit PRIVATE hmco_plugin)
set_target_properties(hmco_bandit PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)

# No product file outside a scenario's folder (engine/scenarios/<name>/) and its Python module
# (analysis/python/hmco/scenarios/<name>.py) names a built-in scenario; hits are listed as file:line.
add_test(NAME ScenarioNames.OnlyTheScenariosOwnFilesNameThem
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scenario_names.py ${PROJECT_SOURCE_DIR})
set_tests_properties(ScenarioNames.OnlyTheScenariosOwnFilesNameThem PROPERTIES LABELS unit)

# A scenario's per-lane state as one table (engine/scenarios/lane_state.hpp), and for every registered
# scenario (the built-ins, the bandit, the reach example linked in) its registration's count against
# what it allocates and hmco plan's bound of it (studies/cli/resource_bounds.cpp).
hmco_add_gtest(test_lane_state
  SOURCES test_lane_state.cpp counting_heap.cpp $<TARGET_OBJECTS:hmco_bandit_linked> $<TARGET_OBJECTS:hmco_reach_linked>
  LIBS hmco_cli hmco_plugin)
