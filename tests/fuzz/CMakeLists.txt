# libFuzzer targets (HMCO_BUILD_FUZZERS, set by the asan preset): built from the asan tree's own
# objects (clang, -fsanitize=address,undefined), so the fuzzers cost three links, not a second
# compile of the engine. Coverage instrumentation (-fsanitize=fuzzer-no-link), which guides the
# fuzzers, is added here to the code they feed — the config layer, the result layer, the summaries
# and the engine's option descriptions and checks — and not to the simulation: its hot loops ran
# 1.8x slower under it, and every sanitized hmco the other tests start runs them.
# Registered with ctest (label `fuzz`): `fuzz_bases` writes the result files the result fuzzers
# edit (this tree's hmco, the studies of tests/fuzz/data) and their seeds; each fuzzer then runs for
# its share of HMCO_FUZZ_SECONDS (read at test time, default 60): study config 2/5, result values
# 2/5, result bytes 1/5. A crash, a sanitizer report or an unexpected exception fails the test; the
# log and the crashing input are kept under build/asan/fuzz/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_FLAGS MATCHES "fsanitize=address")
  message(FATAL_ERROR "HMCO_BUILD_FUZZERS needs clang and -fsanitize=address in CMAKE_CXX_FLAGS (the asan preset)")
endif()
foreach(target hmco_toml_limits hmco_config hmco_results hmco_summary)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
file(GLOB_RECURSE fed_engine_sources ${PROJECT_SOURCE_DIR}/engine/*option*.cpp ${PROJECT_SOURCE_DIR}/engine/fields.cpp
     ${PROJECT_SOURCE_DIR}/engine/scenarios/*registration.cpp ${PROJECT_SOURCE_DIR}/engine/scenarios/registry.cpp)
set_source_files_properties(${fed_engine_sources} DIRECTORY ${PROJECT_SOURCE_DIR}/engine
                            PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)

function(hmco_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()
hmco_add_fuzzer(fuzz_study_config hmco_config)
hmco_add_fuzzer(fuzz_result_values hmco_summary hmco_results HDF5::HDF5 ${HDF5_HL_LIBRARIES})
hmco_add_fuzzer(fuzz_result_bytes hmco_results HDF5::HDF5 ${HDF5_HL_LIBRARIES})

set(work ${PROJECT_BINARY_DIR}/fuzz)
set(runner ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh)
add_test(NAME fuzz_bases COMMAND ${runner} bases ${work} $<TARGET_FILE:hmco> ${Python3_EXECUTABLE})
set_tests_properties(fuzz_bases PROPERTIES FIXTURES_SETUP hmco_fuzz_bases LABELS fuzz TIMEOUT 600)
foreach(spec "fuzz_study_config;2;8192" "fuzz_result_values;2;8192" "fuzz_result_bytes;1;1024")
  list(GET spec 0 name)
  list(GET spec 1 fifths)
  list(GET spec 2 max_len)
  add_test(NAME ${name} COMMAND ${runner} run ${work} $<TARGET_FILE:${name}> ${fifths} ${max_len})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED hmco_fuzz_bases LABELS fuzz TIMEOUT 1800)
endforeach()
