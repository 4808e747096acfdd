#pragma once
// The study a result file describes, rebuilt from the file alone — its shape, parameter and agent
// names and units, sweep axes, seed, streams, replicates and stored config — for writing its runs
// again (`hmco merge`) when the code of its scenario is not in this process: a plugin's scenario
// read without the plugin (studies/cli/plugins.hpp). The cells carry only what the file's layout
// needs (no scenario options), so the Study can shape a ResultWriter and hand out run specs but
// not run anything. A file written from it holds the same data as the file it came from.
#include "analysis/results/result_reader.hpp"
#include "engine/study.hpp"

namespace hmco::results {

// `file` may be read without traces and episodes. Throws FormatError for a file whose stored
// layout a study cannot have (an adapting human's variables: only the built-in scenarios have one;
// an unknown `streams`).
hmco::Study stored_study(const ResultFile& file);

}  // namespace hmco::results
