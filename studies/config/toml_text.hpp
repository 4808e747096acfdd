#pragma once
// TOML text of values and of a whole config. toml++'s own printer writes floats with 17 digits
// (0.9 → 0.90000000000000002) in this build; these print the shortest text that reads back to the
// same double, so resolved configs stay readable and round-trip exactly.
#include <string>
#include <toml++/toml.h>

#include "engine/options.hpp"

namespace hmco::config {

std::string toml_key_text(std::string_view key);       // bare when possible, else "quoted"
std::string toml_value_text(const toml::node& value);   // scalars, arrays, inline tables
std::string double_text(double v);                      // shortest round-trip, always a TOML float

// The whole config: sections in a fixed order ([study], [scenario], [learning], [record],
// [[agents]], [sweep]), keys in schema order, nested tables (init, bounds) inline.
std::string config_text(const toml::table& root, ScenarioKind kind);

}  // namespace hmco::config
