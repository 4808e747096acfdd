#pragma once
// The shape of the study a resolved config describes when its scenario is not registered in this
// process — a plugin's study, read without the plugin (studies/cli/plugins.hpp). What the config
// states without the scenario's code: the [study] table (name, seed, replicates, streams), the
// [sweep] grid (axes in key order, their result-file variables and values), [[agents]]' names, and
// the learning and record keys that shape the traces (max_updates, sync, max_episodes,
// update_on_nmax, n_max, record.episodes). The parameter layout — which only the scenario's
// build_agent knows — is given (the file's param_name and param_units), and must be
// `<agent>.<parameter>` for the config's agents in order. The cells carry only that shape: the
// Study shapes a ResultWriter, hands out run specs and is what analysis/results/study_match.hpp
// checks a file against, but it cannot run.
#include <string>
#include <vector>

#include "engine/study.hpp"

namespace hmco::config {

// ConfigError naming the key for a config that lacks one of those keys (a resolved config states
// every key), holds a value of the wrong type or out of its range, or whose agents the parameter
// layout does not follow.
Study study_shape(const std::string& config_toml, const std::vector<std::string>& param_names,
                  const std::vector<std::string>& param_units, const std::string& source_name);

}  // namespace hmco::config
