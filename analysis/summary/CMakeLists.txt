# hmco_summary: `hmco summarize` — per-cell statistics of a result file (table and CSV).
# summarize.cpp computes the rows from cell_config (a key's value per cell), optimum_error and
# settle_time; summary_columns is the one column list that summary_format prints as table and CSV.
#
# A scenario's own summary (its optimum and error) lives in its folder,
# engine/scenarios/<name>/<name>_summary.cpp, defining `ScenarioSummary <name>_summary()`
# (scenario_summary.hpp); the list of them is generated here, so no source file names a scenario.
file(GLOB HMCO_SCENARIO_SUMMARIES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/scenarios/*/*_summary.cpp)
set(HMCO_SUMMARY_DECLARATIONS "")
set(HMCO_SUMMARY_CALLS "")
foreach(source IN LISTS HMCO_SCENARIO_SUMMARIES)
  get_filename_component(stem ${source} NAME_WE)
  string(APPEND HMCO_SUMMARY_DECLARATIONS "ScenarioSummary ${stem}();\n")
  string(APPEND HMCO_SUMMARY_CALLS "${stem}(), ")
endforeach()
configure_file(scenario_summaries.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/scenario_summaries.cpp @ONLY)
add_library(hmco_summary STATIC
  ${HMCO_SCENARIO_SUMMARIES}
  ${CMAKE_CURRENT_BINARY_DIR}/scenario_summaries.cpp
  cell_config.cpp
  optimum_error.cpp
  settle_time.cpp
  statistics.cpp
  summarize.cpp
  summary_columns.cpp
  summary_format.cpp
  summary_text.cpp
  within_share.cpp)
target_include_directories(hmco_summary PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_summary PUBLIC hmco_results PRIVATE hmco_toml_limits tomlplusplus::tomlplusplus)
