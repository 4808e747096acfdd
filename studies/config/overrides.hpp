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
// An override is exactly one key = one TOML value on one line. Throws ConfigError, naming the
// override, for: a missing '='; an empty or malformed key, or one of more than kMaxKeyParts dotted
// parts; any ASCII control character (newline, tab, …: a newline would smuggle in a second key);
// a value that is not one TOML value (trailing text such as "0.5 learning.alpha0=3" included), is
// followed by a comment ("1 # why": rejected rather than silently dropped; quote a '#' in a string),
// or nests deeper than the limits of toml_limits.hpp.
Override parse_override(const std::string& text);

// Applies in order; the later of two overrides of one key wins. Checks the key exists (for some
// scenario kind); the value itself is checked with the rest of the study afterwards.
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides);

}  // namespace hmco::config
