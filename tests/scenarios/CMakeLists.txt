# Scenarios registered from outside the engine: each one's files plus its registration, and its tests.
hmco_add_gtest(test_scenarios SOURCES gaussian_bandit.cpp test_gaussian_bandit.cpp LIBS hmco_config)
target_include_directories(test_scenarios PRIVATE ${PROJECT_SOURCE_DIR})
