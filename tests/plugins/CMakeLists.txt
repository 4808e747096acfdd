# Scenario plugins (studies/cli/plugins.hpp, engine/scenarios/plugin.hpp): the example of
# examples/scenarios/reach built in-tree as a plugin, as its own CMakeLists.txt builds it against
# an installed hmco (tests/install builds it that way), and linked into its learning tests.
set(reach_dir ${PROJECT_SOURCE_DIR}/examples/scenarios/reach)
add_library(hmco_reach MODULE ${reach_dir}/reach.cpp ${reach_dir}/reach_registration.cpp)
target_link_libraries(hmco_reach PRIVATE hmco_plugin)
set_target_properties(hmco_reach PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
