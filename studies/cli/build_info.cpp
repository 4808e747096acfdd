#include "studies/cli/build_info.hpp"

namespace hmco::cli {
const char* git_commit() { return HMCO_GIT_COMMIT; }
}  // namespace hmco::cli
