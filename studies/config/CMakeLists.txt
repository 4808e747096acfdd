# hmco_config: study TOML → validated, expanded hmco::Study (schema, parse, overrides, grid).
# hmco_toml_limits: the pre-parse size/depth scan (toml_limits.hpp), on its own so that any target
# that parses TOML (e.g. hmco_summary) can link it without the config layer.
add_library(hmco_toml_limits STATIC ${CMAKE_CURRENT_SOURCE_DIR}/toml_limits.cpp)
target_include_directories(hmco_toml_limits PUBLIC ${PROJECT_SOURCE_DIR})

file(GLOB HMCO_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HMCO_CONFIG_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/toml_limits.cpp)
add_library(hmco_config STATIC ${HMCO_CONFIG_SOURCES})
target_include_directories(hmco_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hmco_config PUBLIC hmco_engine hmco_toml_limits tomlplusplus::tomlplusplus)
