#pragma once
// --set key=value overrides (Hydra-style), applied to the parsed study before validation.
// Agents are addressed by name (agents.machine.sigma). A --set on a key that is a sweep axis removes
// the axis (the one value wins); `sweep."scenario.twist_deg"=[0, 90]` replaces or adds an axis.
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace hmco::config {

struct Override {
  std::vector<std::string> path;  // key components, quotes removed: {"sweep", "scenario.twist_deg"}
  toml::table value;              // the parsed value, under key "v"
};

// Parses "key=value"; the value is TOML, and a bare word (fixed, random) is taken as a string.
// Throws ConfigError for a missing '=', an empty or malformed key, or a value that is not TOML.
Override parse_override(const std::string& text);

// Applies in order; the later of two overrides of one key wins. Checks the key exists (for some
// scenario kind); the value itself is checked with the rest of the study afterwards.
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides);

}  // namespace hmco::config
