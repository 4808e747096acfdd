#pragma once
// The command a user types to continue an interrupted `hmco run`, printed whenever a run stops early.
#include <string>

#include "studies/cli/commands.hpp"

namespace hmco::cli {

// A word as a POSIX shell reads it back (single quotes unless it is plainly safe).
std::string shell_quote(const std::string& word);

// Same program, study, output, overrides, seed, threads, lanes and shard, plus --resume.
std::string resume_command(const RunArgs& args, const std::string& output);

}  // namespace hmco::cli
