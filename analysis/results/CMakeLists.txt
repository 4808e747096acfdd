# hmco_results: the HDF5 result-file schema, writer and reader (schema.hpp owns the layout), the run
# journal of unfinished runs, the ownership/publishing of output files, and the `hmco simulate` file.
# HDF5 stays private: the public headers do not include <hdf5.h>.
find_package(ZLIB REQUIRED)  # CRC-32 for the journal and the whole-file checksum (already an HDF5 dependency)
# The writer's run buffer needs neither HDF5's headers nor its library: its own object library, which
# hmco_results and run_buffer_test (built without HDF5) share.
add_library(hmco_run_buffer OBJECT run_buffer.cpp)
target_include_directories(hmco_run_buffer PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hmco_run_buffer PUBLIC hmco_engine)

add_library(hmco_results STATIC
  $<TARGET_OBJECTS:hmco_run_buffer>
  fault_injection.cpp
  file_checksum.cpp
  file_identity.cpp
  h5_handle.cpp
  h5_io.cpp
  output_claim.cpp
  output_files.cpp
  record_check.cpp
  reader_process.cpp
  result_file.cpp
  result_from_journal.cpp
  result_layout.cpp
  result_reader.cpp
  result_records.cpp
  result_writer.cpp
  rollout_file.cpp
  run_journal.cpp
  schema.cpp
  study_match.cpp
  variable_attributes.cpp)
target_include_directories(hmco_results PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/hmco>)
# Installed, the HDF5 libraries are hmco::hdf5, the paths this build linked (hmcoConfig.cmake): a
# consumer needs no find_package(HDF5), whose FindHDF5 needs the C language (a project(x CXX) fails).
target_link_libraries(hmco_results PUBLIC hmco_engine
                                   PRIVATE $<BUILD_INTERFACE:HDF5::HDF5> $<INSTALL_INTERFACE:hmco::hdf5>
                                           ${HDF5_HL_LIBRARIES} ZLIB::ZLIB)
