add_subdirectory(results)
add_subdirectory(summary)
