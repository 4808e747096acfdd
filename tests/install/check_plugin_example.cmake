# ctest's install_plugin_example: cmake --install the build tree into a fresh prefix, build the
# example scenario plugin (examples/scenarios/reach, as installed under share/doc/hmco/examples) as
# a C++-only project with find_package(hmco), then with the installed program: hmco run --plugin,
# hmco summarize without the plugin, two shards (one via --plugin after the subcommand, one via
# HMCO_PLUGINS) merged without the plugin, and the installed Python package loading both files
# without it (read_plugin_results.py: the merged file holds the unsharded file's runs).
# -D BUILD_DIR, SOURCE_DIR, WORK_DIR, PYTHON.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
set(no_plugins ${CMAKE_COMMAND} -E env --unset=HMCO_PLUGINS)  # the readers get no plugin from the caller
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}${err}" PARENT_SCOPE)
endfunction()

step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
set(example ${prefix}/share/doc/hmco/examples/scenarios/reach)
foreach(f include/hmco/engine/scenarios/plugin.hpp lib/cmake/hmco/hmcoTargets.cmake ${example}/CMakeLists.txt
          ${example}/README.md ${example}/reach.toml)
  if(NOT EXISTS ${f} AND NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()
step(${CMAKE_COMMAND} -S ${example} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
step(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j 2)
set(plugin ${WORK_DIR}/build/libhmco_reach.so)
set(hmco ${prefix}/bin/hmco)
set(small --set study.replicates=4 --set learning.max_updates=6 --set learning.n_max=60 -q)

step(${no_plugins} ${hmco} --plugin ${plugin} run ${example}/reach.toml -o ${WORK_DIR}/reach.h5 ${small})
step(${no_plugins} ${hmco} summarize ${WORK_DIR}/reach.h5)
if(NOT step_output MATCHES "12/12 runs finished" OR NOT step_output MATCHES "machine.damping mean" OR
   NOT step_output MATCHES "return")
  message(FATAL_ERROR "hmco summarize of the plugin's file without the plugin: ${step_output}")
endif()
step(${no_plugins} ${hmco} run ${example}/reach.toml --plugin ${plugin} --shard 0/2 -o ${WORK_DIR}/shard0.h5 ${small})
step(${CMAKE_COMMAND} -E env HMCO_PLUGINS=${plugin}
     ${hmco} run ${example}/reach.toml --shard 1/2 -o ${WORK_DIR}/shard1.h5 ${small})
step(${no_plugins} ${hmco} merge -o ${WORK_DIR}/merged.h5 ${WORK_DIR}/shard0.h5 ${WORK_DIR}/shard1.h5)
step(${no_plugins} ${hmco} summarize ${WORK_DIR}/merged.h5)
step(${no_plugins} ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/lib/python3/dist-packages
     ${PYTHON} ${SOURCE_DIR}/tests/install/read_plugin_results.py ${WORK_DIR}/reach.h5 ${WORK_DIR}/merged.h5)
if(NOT step_output MATCHES "^reach 12 runs 3 cells: merged = unsharded\n")
  message(FATAL_ERROR "installed Python package on the plugin's files: '${step_output}'")
endif()
message(STATUS "the reach plugin built with find_package(hmco) in a C++-only project; run, summarized, merged, loaded")
