#pragma once
// Checks one TOML value against its schema row: type, range, finiteness, choices. Used for plain
// keys, --set values and every value of a sweep axis alike, so all three are held to one standard.
#include <string>

#include <toml++/toml.h>

#include "studies/config/key_schema.hpp"

namespace hmco::config {

// Throws ConfigError naming `key` (the user path), the value and the allowed range or values.
void check_value(const KeySpec& spec, const toml::node& value, const std::string& key);

// A number (integer or float) as double; the caller has checked the type.
double number_of(const toml::node& value);

}  // namespace hmco::config
