# ctest's install_consumer: cmake --install the build tree into a fresh prefix, configure and build
# tests/install/consumer against it with find_package(hmco), run the consumer, and read its file
# back with the installed hmco (summarize) and the installed Python package (hmco.load, version).
# -D BUILD_DIR, SOURCE_DIR, WORK_DIR, PYTHON.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()
step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/hmco lib/cmake/hmco/hmcoConfig.cmake lib/cmake/hmco/hmcoConfigVersion.cmake
          include/hmco/engine/study.hpp include/hmco/analysis/results/result_writer.hpp
          lib/python3/dist-packages/hmco/__init__.py lib/python3/dist-packages/hmco/VERSION)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()
step(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK_DIR}/build
     -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
step(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j 2)
step(${WORK_DIR}/build/hmco_consumer ${WORK_DIR}/consumer.h5)
if(NOT step_output MATCHES "runs 4 ")
  message(FATAL_ERROR "the consumer did not run 4 runs: ${step_output}")
endif()
step(${prefix}/bin/hmco summarize ${WORK_DIR}/consumer.h5)
if(NOT step_output MATCHES "4/4 runs finished")
  message(FATAL_ERROR "hmco summarize of the consumer's file: ${step_output}")
endif()
file(STRINGS ${SOURCE_DIR}/VERSION version LIMIT_COUNT 1)
step(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/lib/python3/dist-packages
     ${PYTHON} ${SOURCE_DIR}/tests/install/read_back.py ${WORK_DIR}/consumer.h5)
if(NOT step_output STREQUAL "${version} ${version} 4\n")
  message(FATAL_ERROR "installed Python package: expected '${version} ${version} 4', got '${step_output}'")
endif()
step(${prefix}/bin/hmco --version)
if(NOT step_output MATCHES "hmco ${version} ")
  message(FATAL_ERROR "hmco --version: expected ${version}, got ${step_output}")
endif()
message(STATUS "installed hmco ${version}: consumer built with find_package(hmco), its file read back")
