hmco_add_gtest(test_cli SOURCES test_cli.cpp LIBS hmco_engine LABELS processes)
add_dependencies(test_cli hmco)
# resource_bounds from hmco_cli (with the schema's chunking); its `hmco plan` case is skipped until
# the program is built. The bandit (tests/scenarios) and the reach example (tests/plugins) are linked
# in for the bound of a scenario registered outside the engine.
hmco_add_gtest(test_resource_bounds
  SOURCES test_resource_bounds.cpp $<TARGET_OBJECTS:hmco_bandit_linked> $<TARGET_OBJECTS:hmco_reach_linked>
  LIBS hmco_cli hmco_plugin)
# Hostile command lines and study files given to the hmco program (exit codes, messages, no files).
hmco_add_gtest(test_cli_inputs SOURCES test_cli_inputs.cpp LABELS processes)
add_dependencies(test_cli_inputs hmco)
