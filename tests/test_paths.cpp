#include "tests/test_paths.hpp"

namespace hmco::test {
const char* source_dir() { return HMCO_SOURCE_DIR; }
const char* binary_dir() { return HMCO_BINARY_DIR; }
const char* hmco_exe() { return HMCO_EXE; }
}  // namespace hmco::test
