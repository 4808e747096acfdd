file(GLOB HMCO_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hmco ${HMCO_CLI_SOURCES})
target_link_libraries(hmco PRIVATE hmco_config hmco_summary hmco_results hmco_engine CLI11::CLI11 Threads::Threads
                                   HDF5::HDF5 ${HDF5_HL_LIBRARIES})
target_compile_definitions(hmco PRIVATE HMCO_VERSION="${PROJECT_VERSION}" HMCO_GIT_COMMIT="${HMCO_GIT_COMMIT}"
                                        HMCO_PRESETS_DIR="${PROJECT_SOURCE_DIR}/studies")
# The program sits at the top of the build tree: build/release/hmco.
set_target_properties(hmco PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
