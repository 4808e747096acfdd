include(GoogleTest)
# hmco_add_gtest(NAME SOURCES... LIBS ...): one GoogleTest binary, its tests registered with ctest.
function(hmco_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    HMCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HMCO_BINARY_DIR="${PROJECT_BINARY_DIR}"
    HMCO_EXE="$<TARGET_FILE:hmco>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(engine)
add_subdirectory(studies)
add_subdirectory(analysis)
add_subdirectory(python)
add_subdirectory(reliability)
add_subdirectory(cli)
add_subdirectory(scenarios)
add_subdirectory(beyond)
