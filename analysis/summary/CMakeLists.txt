# hmco_summary: `hmco summarize` — per-cell statistics of a result file (table and CSV).
# summarize.cpp computes the rows from cell_config (a key's value per cell), optimum_error and
# settle_time; summary_columns is the one column list that summary_format prints as table and CSV.
add_library(hmco_summary STATIC
  cell_config.cpp
  optimum_error.cpp
  settle_time.cpp
  statistics.cpp
  summarize.cpp
  summary_columns.cpp
  summary_format.cpp
  summary_text.cpp)
target_include_directories(hmco_summary PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_summary PUBLIC hmco_results PRIVATE hmco_toml_limits tomlplusplus::tomlplusplus)
