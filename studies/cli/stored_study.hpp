#pragma once
// The study a result file or a journal claims to hold, from the config stored in it (the readers
// check the file against it: analysis/results/study_match.hpp). Its scenario registered in this
// process: the study the config layer loads. A scenario that is not — a plugin's, read without the
// plugin (studies/cli/plugins.hpp): the shape the config states without the scenario's code
// (studies/config/study_shape.hpp), with the parameter layout of the file, so `hmco summarize` and
// `hmco merge` read a plugin's files without it. A journal names no parameters: its scenario must
// be loaded.
#include <string>
#include <vector>

#include "engine/study.hpp"

namespace hmco::cli {

// The file's param_name and param_units (ResultFile, ResultInfo) and its schema-3 scenario outputs,
// or none (a journal): what a study of a scenario this process does not have takes from the file.
struct ParamLayout {
  std::vector<std::string> names, units;
  std::vector<OutputColumn> outputs;
};

// FormatError "<path>: the study config stored in the <holder> does not load: ..." when neither does.
Study stored_study(const std::string& config_toml, const std::string& path, const char* holder,
                   const ParamLayout* params);

}  // namespace hmco::cli
