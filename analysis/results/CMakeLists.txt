# hmco_results: the HDF5 result-file schema, writer and reader (schema.hpp owns the layout), the run
# journal of unfinished runs, the ownership/publishing of output files, and the `hmco simulate` file.
# HDF5 stays private: the public headers do not include <hdf5.h>.
find_package(ZLIB REQUIRED)  # CRC-32 for the journal and the whole-file checksum (already an HDF5 dependency)
add_library(hmco_results STATIC
  fault_injection.cpp
  file_checksum.cpp
  file_identity.cpp
  h5_handle.cpp
  h5_io.cpp
  output_claim.cpp
  output_files.cpp
  record_check.cpp
  result_file.cpp
  result_from_journal.cpp
  result_layout.cpp
  result_reader.cpp
  result_records.cpp
  result_writer.cpp
  rollout_file.cpp
  run_buffer.cpp
  run_journal.cpp
  schema.cpp)
target_include_directories(hmco_results PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/hmco>)
target_link_libraries(hmco_results PUBLIC hmco_engine PRIVATE HDF5::HDF5 ${HDF5_HL_LIBRARIES} ZLIB::ZLIB)
