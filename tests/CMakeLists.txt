include(GoogleTest)
option(HMCO_TEST_PCH "Precompile the GoogleTest/GoogleMock headers once for every test binary" ON)
# Test code is compiled at -O1 in an optimised build: it is 30-40% cheaper to compile than -O3, and
# the test binaries spend their time in the libraries they link (compiled with the build's own
# flags), not in their own code. The sanitizer presets set HMCO_TEST_OPTIMISATION=-O0: their test
# code compiles in about half the time of -O1 (the libraries, fuzzers and hmco keep -O1, the level
# the sanitizers' documentation asks for). -ffp-contract=off (root CMakeLists.txt) keeps every value
# the same at any level, so a test's own arithmetic matches the engine's bit for bit.
set(HMCO_TEST_OPTIMISATION "-O1" CACHE STRING "Optimisation flag of test code in Release/RelWithDebInfo builds")
# A binary whose tests run the engine's header code in loops of their own (tests/engine: the serial
# references of the batched-equals-serial tests) keeps -O1 there: at -O0 its ASan pass took 10 s of
# CPU instead of 3.
function(hmco_test_optimisation target)
  cmake_parse_arguments(ARG "OPTIMISED" "" "" ${ARGN})
  if(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
    if(ARG_OPTIMISED)
      target_compile_options(${target} PRIVATE -O1)
    else()
      target_compile_options(${target} PRIVATE ${HMCO_TEST_OPTIMISATION})
    endif()
  endif()
endfunction()
# One precompiled GoogleTest/GoogleMock header, compiled once in the host below and reused by every
# test binary (REUSE_FROM): one compile instead of one per binary (about 5.6 s each at -O3). The
# host is an executable like the tests, so the header is compiled with their flags (-fPIE, the
# optimisation level below); the tests' extra -D definitions are not used by the header.
if(HMCO_TEST_PCH)
  add_executable(hmco_test_pch pch_host.cpp)
  target_link_libraries(hmco_test_pch PRIVATE GTest::gtest GTest::gmock)
  hmco_test_optimisation(hmco_test_pch)
  target_precompile_headers(hmco_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h>)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # clang stamps a PCH with its build time, so every object compiled with it would miss the
    # compiler cache in another build tree (ccache's documented requirement for clang PCHs).
    target_compile_options(hmco_test_pch PRIVATE -Xclang -fno-pch-timestamp)
  endif()
endif()
# This build's paths, in one object every test binary links (tests/test_paths.hpp): the test sources
# carry no absolute path, so the compiler cache serves them to a clone at another path.
add_library(hmco_test_paths OBJECT test_paths.cpp)
target_include_directories(hmco_test_paths PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(hmco_test_paths PRIVATE
  HMCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HMCO_BINARY_DIR="${PROJECT_BINARY_DIR}" HMCO_EXE="$<TARGET_FILE:hmco>")

# hmco_add_gtest(NAME SOURCES... LIBS ... [LABELS ...] [STATISTICAL filter] [PROPERTIES ...]
#                [OPTIMISED]): one
# GoogleTest binary, its tests registered with ctest under LABELS (default `unit`) and with the extra
# test PROPERTIES; the tests that the gtest filter STATISTICAL matches are labelled `statistical`
# instead. The labels the passes of .ci/test select on:
#   unit         fast checks of one piece; every pass runs them (Release, ASan+UBSan, TSan where built);
#   statistical  estimators and learning curves against their expectations: pure arithmetic the
#                sanitizers add nothing to, run by the Release pass only;
#   processes    start hmco, signal it, take locks, read live files: the timing-sensitive part that
#                .ci/stress repeats under load; every pass runs them;
#   mpi          mpirun over 1-3 ranks (release tree only, one test at a time: RESOURCE_LOCK mpi).
function(hmco_add_gtest name)
  cmake_parse_arguments(ARG "OPTIMISED" "STATISTICAL" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} hmco_test_paths GTest::gtest_main GTest::gmock)
  if(ARG_OPTIMISED)
    hmco_test_optimisation(${name} OPTIMISED)
    # its own precompiled header: the shared one is compiled at HMCO_TEST_OPTIMISATION
    if(HMCO_TEST_PCH AND NOT HMCO_TEST_OPTIMISATION STREQUAL "-O1")
      target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <gmock/gmock.h>)
    elseif(HMCO_TEST_PCH)
      target_precompile_headers(${name} REUSE_FROM hmco_test_pch)
    endif()
  else()
    hmco_test_optimisation(${name})
    if(HMCO_TEST_PCH)
      target_precompile_headers(${name} REUSE_FROM hmco_test_pch)
    endif()
  endif()
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  if(ARG_STATISTICAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${ARG_STATISTICAL}"
                         PROPERTIES TIMEOUT 600 LABELS statistical ${ARG_PROPERTIES})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${ARG_STATISTICAL}"
                         PROPERTIES TIMEOUT 600 LABELS "${labels}" ${ARG_PROPERTIES})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS "${labels}" ${ARG_PROPERTIES})
  endif()
endfunction()

add_subdirectory(engine)
add_subdirectory(studies)
add_subdirectory(analysis)
add_subdirectory(plugins)  # before python: it gives pytest the bandit plugin's path
add_subdirectory(python)
add_subdirectory(reliability)
add_subdirectory(cli)
add_subdirectory(scenarios)
add_subdirectory(beyond)
