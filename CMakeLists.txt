cmake_minimum_required(VERSION 3.25)
# The one version number (VERSION): hmco --version, every result file's hmco_version, the CMake
# package version and Python's hmco.__version__ all read it.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/VERSION HMCO_VERSION_TEXT LIMIT_COUNT 1)
project(hmco VERSION ${HMCO_VERSION_TEXT} LANGUAGES C CXX)

option(HMCO_NATIVE "Tune for this CPU (-march=native); off so the default build runs on any x86-64" OFF)
option(HMCO_BUILD_TESTS "Build the GoogleTest suite and register pytest with ctest" ON)
option(HMCO_BUILD_BENCHES "Build the Google Benchmark suites" ON)
# HMCO_MPI: AUTO (default) builds `hmco run` across the ranks of an MPI job when an MPI is found (Debian:
# libopenmpi-dev), ON requires one, OFF is the serial build. The MPI program is the same program: not
# started by an MPI launcher, it runs as the serial one (studies/cli/run_dispatch.cpp).
set(HMCO_MPI AUTO CACHE STRING "hmco run across the ranks of an MPI job: AUTO (when MPI is found), ON, OFF")
set_property(CACHE HMCO_MPI PROPERTY STRINGS AUTO ON OFF)
option(HMCO_BUILD_FUZZERS "Build the libFuzzer targets (tests/fuzz; needs clang and -fsanitize=address in the flags, as the asan preset has)" OFF)
# The Python module hmco._core (studies/python). Off by default under the sanitizers: an
# instrumented module cannot be loaded into an uninstrumented python3.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(hmco_python_module_default OFF)
else()
  set(hmco_python_module_default ON)
endif()
option(HMCO_PYTHON_MODULE "Build hmco._core (hmco.run from Python) when Python's headers and pybind11 are found"
       ${hmco_python_module_default})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# -ffp-contract=off: no FMA contraction, so vector bodies, scalar tails and other ISAs give the same
#   bits (batched == serial, any lane count, any CPU).
# -fno-math-errno: lets sqrt vectorise; -fno-trapping-math: lets the vectoriser evaluate both arms
#   of a select (FP exception flags are never read). Neither changes a result; -ffast-math is
#   deliberately not used.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-math-errno -fno-trapping-math)
if(HMCO_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(HMCO_WITH_MPI OFF)
if(HMCO_MPI STREQUAL "AUTO")
  find_package(MPI QUIET COMPONENTS CXX)
  set(HMCO_WITH_MPI ${MPI_CXX_FOUND})
elseif(HMCO_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  set(HMCO_WITH_MPI ON)
endif()
message(STATUS "hmco: MPI ${HMCO_WITH_MPI} (HMCO_MPI=${HMCO_MPI})")
set(HMCO_BUILD_PYTHON_MODULE OFF)
if(HMCO_PYTHON_MODULE)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)  # Debian: pybind11-dev, /usr/lib/cmake/pybind11
  if(Python3_Development.Module_FOUND AND pybind11_FOUND)
    set(HMCO_BUILD_PYTHON_MODULE ON)
    # The module links the static libraries: position-independent code, without the cost of
    # interposable calls (-fno-semantic-interposition keeps the inlining of a non-PIC build).
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
  else()
    message(STATUS "hmco: the Python module hmco._core is not built (needs python3-dev and pybind11-dev; "
                   "-DHMCO_PYTHON_MODULE=OFF silences this)")
  endif()
endif()

# The git commit is stamped into every result file.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE HMCO_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HMCO_GIT_COMMIT)
  set(HMCO_GIT_COMMIT "unknown")
endif()

add_subdirectory(engine)
add_subdirectory(analysis)
add_subdirectory(studies)

if(HMCO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  if(HMCO_WITH_MPI)
    add_subdirectory(tests/mpi)  # here, not in tests/CMakeLists.txt: only the MPI build has it
  endif()
  if(HMCO_BUILD_FUZZERS)
    add_subdirectory(tests/fuzz)
  endif()
endif()
# cmake --install: the program, hmco::engine and hmco::results with their headers, the Python
# package, and hmcoConfig.cmake for find_package(hmco).
include(cmake/install.cmake)
if(HMCO_BUILD_TESTS)
  add_subdirectory(tests/install)  # a find_package(hmco) consumer built against an installed prefix
endif()

if(HMCO_BUILD_BENCHES)
  find_package(benchmark REQUIRED)
  add_subdirectory(benches)
endif()
