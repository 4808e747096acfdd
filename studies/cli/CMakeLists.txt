# hmco_cli: the subcommands and the steps of `hmco run`, shared by the program and the Python
# module (studies/python); the program adds main() and the MPI dispatch (run_dispatch.cpp).
file(GLOB HMCO_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HMCO_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/run_dispatch.cpp)
add_library(hmco_cli STATIC ${HMCO_CLI_SOURCES})
target_include_directories(hmco_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_cli PUBLIC hmco_config hmco_summary hmco_sensitivity hmco_results hmco_engine Threads::Threads
                                      HDF5::HDF5 ${HDF5_HL_LIBRARIES} ${CMAKE_DL_LIBS})
target_compile_definitions(hmco_cli PRIVATE HMCO_VERSION="${PROJECT_VERSION}")
# The commit and the clone's path reach one file only (build_info.hpp says why).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/build_info.cpp PROPERTIES
                            COMPILE_DEFINITIONS "HMCO_GIT_COMMIT=\"${HMCO_GIT_COMMIT}\";HMCO_PRESETS_DIR=\"${PROJECT_SOURCE_DIR}/studies\"")

add_executable(hmco ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/run_dispatch.cpp)
target_link_libraries(hmco PRIVATE hmco_cli CLI11::CLI11)
target_compile_definitions(hmco PRIVATE HMCO_VERSION="${PROJECT_VERSION}")
# The program sits at the top of the build tree: build/release/hmco.
set_target_properties(hmco PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Scenario plugins (plugins.hpp) run on this program's engine: it exports its symbols (-rdynamic)
# and links every object of hmco_engine, not only those the built-ins reach.
set_target_properties(hmco PROPERTIES ENABLE_EXPORTS ON LINK_LIBRARY_OVERRIDE_hmco_engine WHOLE_ARCHIVE)
