# Result-file tests: schema, writer/reader round trip, writer failure modes, hostile files, the
# `hmco simulate` file; plus the sample writer whose output tests/python checks through h5py/xarray
# (ctest fixture hmco_sample_results).
add_library(hmco_results_sample STATIC sample_results.cpp crafted_files.cpp)
target_link_libraries(hmco_results_sample PUBLIC hmco_results PRIVATE HDF5::HDF5)

hmco_add_gtest(results_test
  SOURCES schema_test.cpp result_round_trip_test.cpp result_writer_test.cpp result_reader_errors_test.cpp result_reader_attributes_test.cpp
          rollout_file_test.cpp reader_process_test.cpp record_check_test.cpp run_journal_size_test.cpp
  LIBS hmco_results_sample hmco_results HDF5::HDF5 ${HDF5_HL_LIBRARIES})

# The study limits (engine/limits.hpp) at and one past each: validation, journal, result file.
hmco_add_gtest(limits_test
  SOURCES limits_test.cpp
  LIBS hmco_results_sample hmco_config hmco_results HDF5::HDF5 ${HDF5_HL_LIBRARIES})

# The writer's buffering on its own, built without HDF5 (neither its headers nor its library).
hmco_add_gtest(run_buffer_test SOURCES run_buffer_test.cpp LIBS hmco_run_buffer hmco_engine)

# Sweep-axis names against the schema's reserved names, with the config layer alone (no hmco_results).
hmco_add_gtest(sweep_axis_names_test SOURCES sweep_axis_names_test.cpp LIBS hmco_config)

add_executable(write_sample_results write_sample_results.cpp)
target_link_libraries(write_sample_results PRIVATE hmco_results_sample)

# Two sample files differing only in the `threads` attribute and the runs' arrival order.
set(sample ${CMAKE_CURRENT_BINARY_DIR}/sample_results.h5)
set(sample_other ${CMAKE_CURRENT_BINARY_DIR}/sample_results_threads8.h5)
add_test(NAME results_write_sample COMMAND write_sample_results ${sample} 2 7)
add_test(NAME results_write_sample_threads8 COMMAND write_sample_results ${sample_other} 8 99)
set_tests_properties(results_write_sample results_write_sample_threads8 PROPERTIES FIXTURES_SETUP hmco_sample_results)
# tests/python passes these to pytest (see tests/python/CMakeLists.txt).
set_property(GLOBAL APPEND PROPERTY HMCO_PYTEST_ENVIRONMENT
             "HMCO_SAMPLE_RESULTS=${sample}" "HMCO_SAMPLE_RESULTS_OTHER=${sample_other}")
set_property(GLOBAL APPEND PROPERTY HMCO_PYTEST_FIXTURES hmco_sample_results)

# summarize and merge on crafted files with a valid checksum: changed HDF5 metadata (never a crash),
# links, storage and configs that do not belong to the file (exit 2 from both).
hmco_add_gtest(hostile_files_test SOURCES hostile_files_test.cpp LIBS hmco_cli HDF5::HDF5)

# `hmco summarize` (analysis/summary): per-cell statistics checked against hand-computed values.
hmco_add_gtest(summary_test
  SOURCES summarize_test.cpp
  LIBS hmco_cli hmco_results_sample HDF5::HDF5 ${HDF5_HL_LIBRARIES})

# The sensitivity estimators (analysis/sensitivity): Ishigami and g-function within their bootstrap
# CIs (statistical), Morris on a linear function, degenerate inputs, the design layer.
hmco_add_gtest(sensitivity_test SOURCES sensitivity_test.cpp LIBS hmco_sensitivity
               STATISTICAL "*Statistical.*")
