#pragma once
// The TOML form of a described field (engine/fields.hpp): a study-file value in the key's units ↔
// the member's value in engine units (degrees ↔ radians). The reader of every options struct and the
// writer of the defaults (and of any struct, for the tests) are these two functions.
#include <span>
#include <string_view>

#include <toml++/toml.h>

#include "engine/fields.hpp"

namespace hmco::config {

// A validated TOML value of the field as the member holds it. std::logic_error for a value of the
// wrong kind (the schema checks values before they are read).
FieldValue field_value(const Field& field, const toml::node& value);

// The value as a TOML value, under key "v" of the returned table.
toml::table toml_value(const Field& field, const FieldValue& value);

// The user path of a field's key: agents.* keys below `agent` ("agents.machine.sigma").
std::string user_path(const Field& field, std::string_view agent);

// Every field of `fields` from the tree into *options (agents.* keys below `agent`). An absent
// optional field keeps its value; any other absent key is a std::logic_error (defaults not filled).
void read_fields(const toml::table& root, std::span<const Field> fields, std::string_view agent, void* options);

// Every field of *options into the tree (agents.* keys below `agent`, which must exist), replacing
// what is there.
void write_fields(toml::table& root, std::span<const Field> fields, std::string_view agent, const void* options);

}  // namespace hmco::config
