#pragma once
// A result file read and checked as every reader of a file it did not write checks it: the schema
// and values (results::read_results), its stored config (stored_study.hpp) and the file against the
// study that config describes (results::check_matches_study). `hmco summarize` and hmco.load (through
// hmco._core.check_result_file) share it. libhdf5 parses the file: call it inside a reader process
// (analysis/results/reader_process.hpp).
#include <string>

#include "analysis/results/result_reader.hpp"

namespace hmco::cli {

// Throws results::FormatError (results::TooLargeError past read.max_bytes).
results::ResultFile read_checked_result(const std::string& path, const results::ReadOptions& read);

// The checks of read_checked_result in a reader process, holding a block of runs at a time
// (results::check_results): the checks alone, in bounded memory.
void check_result_file(const std::string& path, const results::ReadOptions& read);

}  // namespace hmco::cli
