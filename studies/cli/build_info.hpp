#pragma once
// The git commit this program was built from (stamped into result files and --version). It lives in
// one translation unit (build_info.cpp) so that a new commit recompiles that file only: the rest of
// the program compiles to the same objects and the compiler cache serves them.
namespace hmco::cli {
const char* git_commit();
}  // namespace hmco::cli
