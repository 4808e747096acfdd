#pragma once
// Where this build's sources, build tree and hmco program are, for the tests. Defined in one small
// object (tests/test_paths.cpp, compiled with the paths) so that the test sources themselves carry
// no absolute path: they compile to the same object in every clone, and the compiler cache
// (cmake/ccache_launcher) serves a clone at another path.
namespace hmco::test {
const char* source_dir();  // the source tree (CMake's PROJECT_SOURCE_DIR)
const char* binary_dir();  // this build tree (PROJECT_BINARY_DIR)
const char* hmco_exe();    // this build's hmco program
}  // namespace hmco::test
