# hmco_results: the HDF5 result-file schema, writer and reader (schema.hpp owns the layout).
# HDF5 stays private: the public headers do not include <hdf5.h>.
add_library(hmco_results STATIC
  h5_handle.cpp
  h5_io.cpp
  schema.cpp
  result_writer.cpp
  result_reader.cpp
  result_salvage.cpp)
target_include_directories(hmco_results PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_results PUBLIC hmco_engine PRIVATE HDF5::HDF5 ${HDF5_HL_LIBRARIES})
