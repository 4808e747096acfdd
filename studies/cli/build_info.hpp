#pragma once
// What this build stamps into the program: the git commit (result files and --version) and where the
// shipped studies are (`hmco presets`). They live in one translation unit (build_info.cpp) so that a
// new commit or another clone's path recompiles that file only: the rest of the program compiles to
// the same objects and the compiler cache serves them.
namespace hmco::cli {
const char* git_commit();
const char* presets_dir();  // the source tree's studies/
}  // namespace hmco::cli
