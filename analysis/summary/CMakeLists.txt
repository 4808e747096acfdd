# hmco_summary: `hmco summarize` — per-cell statistics of a result file (table and CSV).
add_library(hmco_summary STATIC statistics.cpp summarize.cpp)
target_include_directories(hmco_summary PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_summary PUBLIC hmco_results PRIVATE hmco_toml_limits tomlplusplus::tomlplusplus)
