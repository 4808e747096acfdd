hmco_add_gtest(test_cli SOURCES test_cli.cpp LIBS hmco_engine)
add_dependencies(test_cli hmco)
