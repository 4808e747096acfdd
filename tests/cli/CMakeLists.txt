hmco_add_gtest(test_cli SOURCES test_cli.cpp LIBS hmco_engine)
add_dependencies(test_cli hmco)
# resource_bounds is compiled in (with the schema's chunking), so the test needs neither the hmco
# program nor libhdf5; its `hmco plan` case is skipped until the program is built.
hmco_add_gtest(test_resource_bounds
  SOURCES test_resource_bounds.cpp ${PROJECT_SOURCE_DIR}/studies/cli/resource_bounds.cpp
          ${PROJECT_SOURCE_DIR}/analysis/results/schema.cpp
  LIBS hmco_config hmco_engine)
# Hostile command lines and study files given to the hmco program (exit codes, messages, no files).
hmco_add_gtest(test_cli_inputs SOURCES test_cli_inputs.cpp)
add_dependencies(test_cli_inputs hmco)
