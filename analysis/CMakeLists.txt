add_subdirectory(results)
add_subdirectory(summary)
add_subdirectory(sensitivity)
