# hmco_config: study TOML → validated, expanded hmco::Study (schema, parse, overrides, grid).
# The pre-parse size/depth scan is engine/toml_limits.hpp (hmco_toml_limits, engine/CMakeLists.txt).
file(GLOB HMCO_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hmco_config STATIC ${HMCO_CONFIG_SOURCES})
target_include_directories(hmco_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_config PUBLIC hmco_engine hmco_toml_limits tomlplusplus::tomlplusplus)
