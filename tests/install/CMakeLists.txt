# find_package(hmco) from an installed prefix (check_consumer.cmake). The build tree must be complete
# (cmake --install installs the built program and libraries), as after `cmake --build`. Only in a
# plain build: the consumer is compiled without sanitizer flags.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  return()
endif()
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -D BUILD_DIR=${PROJECT_BINARY_DIR} -D SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -D WORK_DIR=${PROJECT_BINARY_DIR}/test_scratch/install -D PYTHON=${Python3_EXECUTABLE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900)
# The example scenario plugin built against an installed prefix and run through the installed program
# and Python package (check_plugin_example.cmake).
add_test(NAME install_plugin_example
         COMMAND ${CMAKE_COMMAND} -D BUILD_DIR=${PROJECT_BINARY_DIR} -D SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -D WORK_DIR=${PROJECT_BINARY_DIR}/test_scratch/install_plugin -D PYTHON=${Python3_EXECUTABLE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plugin_example.cmake)
set_tests_properties(install_plugin_example PROPERTIES TIMEOUT 900 LABELS processes)
