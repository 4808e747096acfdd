hmco_add_gtest(test_engine
  SOURCES test_rng.cpp test_angle_policy.cpp test_estimator.cpp test_update.cpp test_joystick.cpp
          test_joystick_statistics.cpp test_runner.cpp test_seesaw.cpp test_isa.cpp test_rbf.cpp
          test_rbf_golden.cpp
  LIBS hmco_engine
  OPTIMISED  # its batched-equals-serial references run engine header code (tests/CMakeLists.txt)
  # estimators and learning outcomes against their expectations over many runs (tens of seconds
  # under a sanitizer, which adds nothing to pure arithmetic): the release pass runs them
  STATISTICAL "JoystickStatistics.*:SeesawGradient.*:RbfRunner.FinalThetaAgreesStatisticallyWithTheScalarPath")
target_include_directories(test_engine PRIVATE ${PROJECT_SOURCE_DIR})
# engine/options: enum name tables and hmco::is_valid (its own binary: cheap to build and run).
hmco_add_gtest(test_options SOURCES test_options.cpp LIBS hmco_engine)
target_include_directories(test_options PRIVATE ${PROJECT_SOURCE_DIR})
