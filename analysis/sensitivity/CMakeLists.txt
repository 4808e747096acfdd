# hmco_sensitivity: global sensitivity indices of a design (README.md beside this file).
# sobol_indices and morris are the estimators (no file, no HDF5); design_indices applies them to a
# design's cells (sweep groups); cell_metric picks the outcome per cell from `hmco summarize`'s rows;
# design_file reads the design from a result file; sensitivity_format prints the table and CSV.
add_library(hmco_sensitivity STATIC
  cell_metric.cpp
  design_file.cpp
  design_indices.cpp
  morris.cpp
  sensitivity_format.cpp
  sobol_indices.cpp)
target_include_directories(hmco_sensitivity PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_sensitivity PUBLIC hmco_summary hmco_results PRIVATE HDF5::HDF5)
