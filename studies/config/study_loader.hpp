#pragma once
// The study-config layer's entry points: a study TOML (plus --set overrides) → a validated,
// fully expanded hmco::Study, or a ConfigError naming the offending key and its allowed values.
// Everything is checked before any work starts; nothing is dropped or fixed up silently.
#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "engine/study.hpp"
#include "studies/config/config_error.hpp"

namespace hmco::config {

// Loading stopped because `stop` became true (SIGINT/SIGTERM during a long sweep expansion); the
// commands exit 130 (interrupted), having written nothing.
class LoadInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads and loads a study file; study.name defaults to the file's stem. The file must be a regular
// file (a FIFO or a device is refused, never waited on). `stop`, when given, is polled while the
// sweep expands (LoadInterrupted).
Study load_study_file(const std::string& path, const std::vector<std::string>& overrides,
                      const std::atomic<bool>* stop = nullptr);
// Same from text; `source_name` names the text in messages and gives the default study.name (its stem).
Study load_study_text(const std::string& toml_text, const std::vector<std::string>& overrides,
                      const std::string& source_name, const std::atomic<bool>* stop = nullptr);

// `text` parsed as TOML after the size/depth pre-scan (toml_limits.hpp); ConfigError naming
// `source_name` for a text over a limit or not valid TOML.
toml::table parse_toml(const std::string& text, const std::string& source_name);

// What `hmco plan` prints: axes, one line per cell with its axis values, run count and an upper bound
// on the environment steps (Σ over cells of replicates × episode bound × horizon).
std::string plan_text(const Study& s);

// Upper bound on the episodes of one run of `cell` (max_episodes, and max_updates·n_max per agent
// when every loop ends in an update).
std::int64_t episode_bound(const CellOptions& cell);

// The key table as Markdown, for the README (defined with the schema).
std::string describe_keys();

}  // namespace hmco::config
