# Scenario plugins (studies/cli/plugins.hpp, engine/scenarios/plugin.hpp): the example of
# examples/scenarios/reach built in-tree as a plugin, as its own CMakeLists.txt builds it against
# an installed hmco (tests/install builds it that way), and linked into its learning tests.
set(reach_dir ${PROJECT_SOURCE_DIR}/examples/scenarios/reach)
add_library(hmco_reach MODULE ${reach_dir}/reach.cpp ${reach_dir}/reach_registration.cpp)
target_link_libraries(hmco_reach PRIVATE hmco_plugin)
set_target_properties(hmco_reach PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)

# The same sources linked into test programs, registered at static initialisation (reach_linked.cpp).
add_library(hmco_reach_linked OBJECT ${reach_dir}/reach.cpp ${reach_dir}/reach_registration.cpp reach_linked.cpp)
target_include_directories(hmco_reach_linked PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_reach_linked PUBLIC hmco_plugin hmco_config)
hmco_add_gtest(test_reach SOURCES test_reach.cpp $<TARGET_OBJECTS:hmco_reach_linked> LIBS hmco_config hmco_plugin)
hmco_add_gtest(test_reach_learning SOURCES test_reach_learning.cpp $<TARGET_OBJECTS:hmco_reach_linked>
               LIBS hmco_config hmco_plugin LABELS statistical)

# Libraries the loader must refuse (bad_plugin.cpp): plugins/bad/libhmco_bad_<case>.so.
set(hmco_bad_plugins no_stamp other_version other_abi other_layout other_stamp no_memory taken_name)
foreach(case ${hmco_bad_plugins})
  add_library(hmco_bad_${case} MODULE bad_plugin.cpp)
  target_link_libraries(hmco_bad_${case} PRIVATE hmco_plugin)
  target_compile_definitions(hmco_bad_${case} PRIVATE BAD_PLUGIN_${case})
  set_target_properties(hmco_bad_${case} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins/bad)
  list(APPEND hmco_bad_plugin_targets hmco_bad_${case})
endforeach()

# The shape of a study whose scenario is not loaded (studies/config/study_shape.hpp), what hmco
# summarize and merge check a plugin's file against without the plugin.
hmco_add_gtest(test_study_shape SOURCES test_study_shape.cpp $<TARGET_OBJECTS:hmco_reach_linked>
               LIBS hmco_results hmco_config hmco_plugin HDF5::HDF5)

# The hmco program with plugins: refusals, every command, shards, resume, threads/lanes/ISA.
hmco_add_gtest(test_plugins SOURCES test_plugins.cpp LIBS hmco_results HDF5::HDF5 LABELS processes)
add_dependencies(test_plugins hmco hmco_bandit hmco_reach ${hmco_bad_plugin_targets})

# pytest: the bandit plugin for tests/python/test_stats_agree.py (registered before tests/python is
# added), and Python with plugins (test_python_plugins.py), a ctest of its own: the registry is read
# once per process.
set_property(GLOBAL APPEND PROPERTY HMCO_PYTEST_ENVIRONMENT "HMCO_BANDIT_PLUGIN=$<TARGET_FILE:hmco_bandit>")
get_filename_component(hmco_python_package ${PROJECT_SOURCE_DIR}/analysis/python ABSOLUTE)
set(plugin_pytest_environment "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${hmco_python_package}"
    "HMCO_EXE=$<TARGET_FILE:hmco>" "HMCO_TEST_PLUGINS=${PROJECT_BINARY_DIR}/plugins")
if(TARGET hmco_python)
  list(APPEND plugin_pytest_environment "HMCO_CORE=$<TARGET_FILE:hmco_python>")
endif()
add_test(NAME pytest_plugins
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(pytest_plugins PROPERTIES ENVIRONMENT "${plugin_pytest_environment}" TIMEOUT 600
                                               LABELS "python;processes" COST 50)
