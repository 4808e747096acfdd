hmco_add_gtest(test_study_config
  SOURCES test_defaults.cpp test_sweep.cpp test_overrides.cpp test_errors.cpp test_round_trip.cpp
          test_input_limits.cpp test_option_fields.cpp test_design.cpp test_design_points.cpp
  LIBS hmco_config)
