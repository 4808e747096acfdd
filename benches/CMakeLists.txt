# Google Benchmark suites, the scalar reference and the memory driver (DESIGN.md "Performance").
# Only configured when HMCO_BUILD_BENCHES is ON (top level). Timings are never asserted, so nothing
# here is registered with ctest. `benches/run_all` builds and runs all of it.

# The scalar reference: one run at a time, array-of-structs, std::mt19937_64 + normal_distribution.
add_library(hmco_scalar_reference STATIC scalar_reference/scalar_reference.cpp)
target_include_directories(hmco_scalar_reference PUBLIC ${PROJECT_SOURCE_DIR})

function(hmco_add_bench name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE hmco_engine benchmark::benchmark ${ARGN})
endfunction()

hmco_add_bench(bench_env_step)
hmco_add_bench(bench_rbf)
hmco_add_bench(bench_rbf_bound)
hmco_add_bench(bench_policy_update)
hmco_add_bench(bench_study)
hmco_add_bench(bench_scalar hmco_scalar_reference)

# A plain driver (no Google Benchmark) whose peak RSS run_all measures with /usr/bin/time -v.
add_executable(bench_memory_driver bench_memory_driver.cpp)
target_include_directories(bench_memory_driver PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_memory_driver PRIVATE hmco_engine)

# One rbf study run once, for callgrind's instruction counts (benches/results/2026-12-22-rbf-instructions.md).
add_executable(rbf_instructions_driver rbf_instructions_driver.cpp)
target_include_directories(rbf_instructions_driver PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rbf_instructions_driver PRIVATE hmco_engine)

add_custom_target(hmco_benches DEPENDS bench_env_step bench_rbf bench_rbf_bound bench_policy_update bench_study
                                       bench_scalar bench_memory_driver rbf_instructions_driver)
