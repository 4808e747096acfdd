#pragma once
// A result file against the study it claims to hold. The checksum says the bytes are the ones that
// were stamped; the schema checks say the file is well-formed; this check says its structure is the
// one the writer (result_layout.cpp) gives that study — so a file whose `config_toml` was replaced
// (another scenario's config, a replicate count that disagrees with the data) is refused
// instead of being read under the wrong config. Both C++ readers use it: `hmco summarize` against
// the study the file's own `config_toml` loads to, `hmco merge` against the study being merged (the
// same config in every input). hmco.load (analysis/python/hmco/io.py) checks the same facts.
#include <string>

#include "analysis/results/result_reader.hpp"
#include "engine/study.hpp"

namespace hmco::results {

// The first difference between the structure of `file` (as read_file_structure or read_results
// fill it) and the one the writer gives `study`, or "" if none: the dimension lengths (run, update,
// param, cell, agent, episode), the root attributes study_name, seed, streams, cells_correlated and
// replicates, param_name, param_units and agent_name, every sweep axis (variable, config_key, kind
// and its value in every cell), and the scenario outputs (names and shapes, study_output_columns).
std::string study_mismatch(const ResultFile& file, const hmco::Study& study);

// FormatError "<path>: the file does not match its config (...): <difference>" if there is one.
void check_matches_study(const ResultFile& file, const hmco::Study& study);

}  // namespace hmco::results
