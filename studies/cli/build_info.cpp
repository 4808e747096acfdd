#include "studies/cli/build_info.hpp"

namespace hmco::cli {
const char* git_commit() { return HMCO_GIT_COMMIT; }
const char* presets_dir() { return HMCO_PRESETS_DIR; }
}  // namespace hmco::cli
