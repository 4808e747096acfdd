# libFuzzer targets (HMCO_BUILD_FUZZERS, set by the asan preset): built from the asan tree's own
# objects, which that preset compiles with clang and -fsanitize=address,undefined,fuzzer-no-link, so
# the fuzzers cost three links, not a second compile of the engine. Registered with ctest (label
# `fuzz`): `fuzz_bases` writes the result files the result fuzzers edit (this tree's hmco, the
# studies of tests/fuzz/data) and their seeds; each fuzzer then runs for its share of
# HMCO_FUZZ_SECONDS (read at test time, default 60): study config 2/5, result values 2/5, result
# bytes 1/5. A crash, a sanitizer report or an unexpected exception fails the test; the log and the
# crashing input are kept under build/asan/fuzz/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(FATAL_ERROR "HMCO_BUILD_FUZZERS needs clang and -fsanitize=fuzzer-no-link in CMAKE_CXX_FLAGS (the asan preset)")
endif()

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
