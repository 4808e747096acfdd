#pragma once
// The declarative key schema of a study file: one row per config key with its type, allowed range,
// default and meaning. Parsing, validation, --set, sweep checks and the README key table
// (describe_keys) all read this one table, so a key is added in exactly one place: a shared key in
// key_schema.cpp, a scenario's key in its registration (engine/scenarios/<name>_registration.cpp). What the engine
// also needs is defined in engine/options.hpp and read from there: the numeric ranges of CellOptions
// fields (hmco::option_ranges), the enum choices (each enum's name table) and the cross-field rules
// (hmco::is_valid, applied by build_cell); tests/studies/test_schema_consistency.cpp checks that the
// defaults written here are the structs' defaults.
//
// Paths are dotted; agent keys use `*` for the agent's name ("agents.*.sigma"), which the user
// writes as the agent's name in --set and [sweep] ("agents.machine.sigma").
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "engine/options.hpp"
#include "engine/scenarios/scenario_keys.hpp"

namespace hmco::config {

// The row types are the engine's (engine/scenarios/scenario_keys.hpp), so that a scenario's
// registration can declare its own keys.
using hmco::KeySpec;
using hmco::KindDefault;
using hmco::Scope;
using hmco::ValueType;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// study.name names the default output file (<name>.h5 in the working directory), so it must be a
// plain file name: no '/', no "..", no hidden file, short enough for any file system.
inline constexpr std::size_t kMaxStudyNameLength = 100;

// The shared rows and every registered scenario's rows (engine/scenarios/registry.hpp), in the
// order `hmco keys` prints them: each section's shared keys, then the scenarios' keys of it.
const std::vector<KeySpec>& key_schema();

bool in_scope(const KeySpec& spec, ScenarioKind kind);
// The spec of a leaf key for this scenario kind, or nullptr.
const KeySpec* find_key(std::string_view schema_path, ScenarioKind kind);
// Any kind (to tell "unknown" from "belongs to another scenario kind").
const KeySpec* find_key_any(std::string_view schema_path);
// True when some key of this kind lies below `schema_path` (it names a table such as agents.*.init).
bool is_table_prefix(std::string_view schema_path, ScenarioKind kind);
bool is_table_prefix_any(std::string_view schema_path);

// The default literal for `kind` (empty when the key has none or a derived one).
std::string_view default_literal(const KeySpec& spec, ScenarioKind kind);
// "[0, 1)", "\"a\", \"b\"", … — the allowed values as the error messages and the docs show them.
std::string allowed_text(const KeySpec& spec);
// A range bound as people write it: 100000, 1e12, 0.5, -inf (shortest round-trip otherwise).
std::string bound_text(double v);
// "[0, 1)", "(0, inf)": the interval notation of allowed_text, for ranges outside the schema too.
std::string interval_text(double lo, double hi, bool lo_open, bool hi_open);
std::vector<std::string> choice_list(const KeySpec& spec);
const char* type_name(ValueType t);
const char* kind_name(ScenarioKind kind);
// The kinds that know the key or table `schema_path` ("seesaw", "joystick or seesaw"), for messages.
std::string owner_kinds_text(std::string_view schema_path);

// One row of the key table as `hmco keys` shows it (plain text; "agents.<name>.sigma" for agent
// keys; `meaning` starts with the scenario kind of a kind's key and ends "— not sweepable" for a
// key that cannot be swept). hmco.keys() returns these rows.
struct KeyRow {
  std::string key, type, default_value, allowed, meaning;
};
std::vector<KeyRow> key_rows();

// The key table as Markdown (key, type, default, allowed, meaning), for the README.
std::string describe_keys();

}  // namespace hmco::config
