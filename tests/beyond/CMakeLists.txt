# Beyond the thesis: the sync freeze (engine/MODEL.md §6.3), the adapting seesaw human (§6.4) and
# the task that changes (§6.5), the adapting joystick human (§6.4).
hmco_add_gtest(test_beyond SOURCES test_sync.cpp test_seesaw_human.cpp test_joystick_human.cpp test_twist_schedule.cpp LIBS hmco_engine)
target_include_directories(test_beyond PRIVATE ${PROJECT_SOURCE_DIR})
