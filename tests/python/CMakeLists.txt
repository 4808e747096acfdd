# pytest, one ctest test per test file (pytest_<file>, label python), so that ctest -j runs them
# side by side with each other and with the GoogleTest binaries. A test directory that produces inputs for a
# pytest file registers them before this folder is added (tests/CMakeLists.txt order):
#   set_property(GLOBAL APPEND PROPERTY HMCO_PYTEST_ENVIRONMENT "NAME=value")   # env var for pytest
#   set_property(GLOBAL APPEND PROPERTY HMCO_PYTEST_FIXTURES fixture_name)     # ctest FIXTURES_SETUP name
# A pytest file whose input variable is unset skips (so `pytest tests/python` by hand still runs).
set_property(GLOBAL APPEND PROPERTY HMCO_PYTEST_ENVIRONMENT "HMCO_EXE=$<TARGET_FILE:hmco>")  # test_stats_agree.py
if(TARGET hmco_python)  # test_python_*.py: this build's hmco._core (they skip without it)
  set_property(GLOBAL APPEND PROPERTY HMCO_PYTEST_ENVIRONMENT "HMCO_CORE=$<TARGET_FILE:hmco_python>")
endif()
get_property(pytest_environment GLOBAL PROPERTY HMCO_PYTEST_ENVIRONMENT)
get_property(pytest_fixtures GLOBAL PROPERTY HMCO_PYTEST_FIXTURES)
get_filename_component(hmco_python_package ${CMAKE_CURRENT_SOURCE_DIR}/../../analysis/python ABSOLUTE)

file(GLOB pytest_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${pytest_files})
  get_filename_component(stem ${file} NAME_WE)
  # A file that starts processes or sends signals is also part of the timing-sensitive set (.ci/stress).
  file(READ ${file} text)
  set(labels python)
  if(text MATCHES "subprocess|os\\.kill|signal\\.")
    list(APPEND labels processes)
  endif()
  add_test(NAME pytest_${stem}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(pytest_${stem} PROPERTIES
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${hmco_python_package};${pytest_environment}"
    FIXTURES_REQUIRED "${pytest_fixtures}"
    LABELS "${labels}"
    COST 50  # a pytest file outlasts most GoogleTest cases: started early on a cold tree
    TIMEOUT 600)
endforeach()
