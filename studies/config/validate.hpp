#pragma once
// Validation of a parsed study against the key schema, before any work: every key known for the
// scenario kind, every value of the right type and range, agents well formed, every sweep axis
// sweepable and each of its values valid. Then defaults are filled in, so the tree is complete.
#include <atomic>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "engine/options.hpp"
#include "studies/config/key_schema.hpp"

namespace hmco::config {

// Before overrides: top-level shape, the agents array (one default "machine" agent when absent),
// and agent names (filled when missing, valid, unique) so that --set can address agents by name.
void normalize_agents(toml::table& root);

// scenario.kind (required).
ScenarioKind scenario_kind(const toml::table& root);

// Every key and value of the tree, plus the per-study agent checks (overlapping learns).
void validate_tree(const toml::table& root, ScenarioKind kind);

struct AxisDef {
  std::string key;          // user path, e.g. "agents.machine.sigma"
  const KeySpec* spec = nullptr;
  const toml::array* values = nullptr;  // points into the validated tree
};
// The [sweep] table, in toml++ iteration order (sorted by key). `stop` as expand_grid's
// (LoadInterrupted between values).
std::vector<AxisDef> validate_sweep(const toml::table& root, ScenarioKind kind, const std::atomic<bool>* stop = nullptr);

// Fills every plain default (study.name = `default_name`).
void fill_defaults(toml::table& root, ScenarioKind kind, const std::string& default_name);
// Fills the defaults that follow other keys (twist_deg_end, start_pos, sigma_min) unless their source
// key is in `swept`: then each cell derives its own. Returns the paths it set (each was absent).
std::vector<std::string> fill_derived_defaults(toml::table& root, ScenarioKind kind, const std::set<std::string>& swept);

}  // namespace hmco::config
