# hmco_engine: the simulation library. No file I/O, no CLI. Its process-wide state is set once and
# read-only after: the instruction-set level (isa.hpp: the best the CPU has, or HMCO_ISA) and the
# scenario registry (scenarios/registry.hpp); everything else is passed in.
file(GLOB_RECURSE HMCO_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(hmco_engine STATIC ${HMCO_ENGINE_SOURCES})
target_include_directories(hmco_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/hmco>)
target_link_libraries(hmco_engine PUBLIC Eigen3::Eigen TBB::tbb)
