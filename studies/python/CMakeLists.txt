# hmco._core, the native module of the Python package (analysis/python/hmco): built when the root
# CMakeLists.txt found Python's headers and pybind11 (HMCO_PYTHON_MODULE). It is written to
# build/<preset>/python/hmco/ (what ctest's pytest loads, via HMCO_CORE) and copied next to the
# package sources, so that PYTHONPATH=analysis/python finds it (git-ignored; the last build wins).
file(GLOB HMCO_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no LTO (the engine's objects are the program's, compiled once) and no strip.
pybind11_add_module(hmco_python MODULE NO_EXTRAS ${HMCO_PYTHON_SOURCES})
target_link_libraries(hmco_python PRIVATE hmco_cli)
target_compile_definitions(hmco_python PRIVATE HMCO_VERSION="${PROJECT_VERSION}")
# Scenario plugins load into the module (studies/cli/plugins.hpp): every object of hmco_engine is in it.
set_target_properties(hmco_python PROPERTIES LINK_LIBRARY_OVERRIDE_hmco_engine WHOLE_ARCHIVE OUTPUT_NAME _core
                                             LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/hmco)
add_custom_command(TARGET hmco_python POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:hmco_python>
                           ${PROJECT_SOURCE_DIR}/analysis/python/hmco/
                   COMMENT "Copying hmco._core into analysis/python/hmco")
