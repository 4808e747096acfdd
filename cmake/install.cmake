# cmake --install BUILD --prefix P: P/bin/hmco; P/lib/libhmco_engine.a, libhmco_results.a; their
# headers under P/include/hmco (included as "engine/study.hpp", as in the tree); the example
# scenario plugins under P/share/doc/hmco/examples; the Python package
# under P/lib/python3/dist-packages/hmco (with the VERSION it reads, and its native module _core when
# it was built); and P/lib/cmake/hmco with the
# imported targets hmco::engine and hmco::results, which carry their Eigen, TBB, HDF5 and zlib
# dependencies (hmcoConfig.cmake finds them again in the consumer), and hmco::plugin, what a
# scenario plugin compiles with (engine/CMakeLists.txt).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set_target_properties(hmco_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(hmco_results PROPERTIES EXPORT_NAME results)
set_target_properties(hmco_plugin PROPERTIES EXPORT_NAME plugin)
install(TARGETS hmco RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS hmco_engine hmco_results hmco_plugin EXPORT hmcoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hmco)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hmco/engine
        FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/analysis/results/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hmco/analysis/results
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_SOURCE_DIR}/engine/MODEL.md ${PROJECT_SOURCE_DIR}/analysis/results/FORMAT.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/hmco)
# The example scenario plugins (DESIGN.md "Writing a scenario"), buildable from here against this prefix.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/hmco/examples)

set(HMCO_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
    "Where cmake --install puts the Python package hmco (relative to the prefix)")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/analysis/python/hmco DESTINATION ${HMCO_PYTHON_DIR}
        PATTERN "__pycache__" EXCLUDE PATTERN "_core*.so" EXCLUDE)  # the in-tree copy: the target's own below
install(FILES ${PROJECT_SOURCE_DIR}/VERSION DESTINATION ${HMCO_PYTHON_DIR}/hmco)
if(TARGET hmco_python)  # the native module hmco._core, in the package it belongs to
  install(TARGETS hmco_python LIBRARY DESTINATION ${HMCO_PYTHON_DIR}/hmco)
endif()

install(EXPORT hmcoTargets NAMESPACE hmco:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hmco)
set(HMCO_HDF5_LINK_LIBRARIES "${HDF5_C_LIBRARIES}")  # hmcoConfig.cmake's hmco::hdf5
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hmcoConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/hmcoConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hmco)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hmcoConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hmcoConfig.cmake ${PROJECT_BINARY_DIR}/hmcoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hmco)
