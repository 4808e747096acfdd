#pragma once
// The study-config layer's entry points: a study TOML (plus --set overrides) → a validated,
// fully expanded hmco::Study, or a ConfigError naming the offending key and its allowed values.
// Everything is checked before any work starts; nothing is dropped or fixed up silently.
#include <string>
#include <vector>

#include "engine/study.hpp"
#include "studies/config/config_error.hpp"

namespace hmco::config {

// Reads and loads a study file; study.name defaults to the file's stem.
Study load_study_file(const std::string& path, const std::vector<std::string>& overrides);
// Same from text; `source_name` names the text in messages and gives the default study.name (its stem).
Study load_study_text(const std::string& toml_text, const std::vector<std::string>& overrides,
                      const std::string& source_name);

// What `hmco plan` prints: axes, one line per cell with its axis values, run count and an upper bound
// on the environment steps (Σ over cells of replicates × episode bound × horizon).
std::string plan_text(const Study& s);

// Upper bound on the episodes of one run of `cell` (max_episodes, and max_updates·n_max per agent
// when every loop ends in an update).
std::int64_t episode_bound(const CellOptions& cell);

// The key table as Markdown, for the README (defined with the schema).
std::string describe_keys();

}  // namespace hmco::config
