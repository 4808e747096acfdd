#pragma once
// The key table of a study file, derived from the options' descriptions (engine/fields.hpp): one
// row per described field — the study's (hmco::study_fields), the shared structs'
// (hmco::shared_options) and every registered scenario's (ScenarioRegistration::options) — with the
// scenario kinds that know it. Parsing, validation, --set, sweep checks, defaults and `hmco keys`
// read these rows; nothing here restates a key, a range or a default.
//
// Paths are dotted; agent keys use `*` for the agent's name ("agents.*.sigma"), which the user
// writes as the agent's name in --set and [sweep] ("agents.machine.sigma").
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/option_groups.hpp"
#include "engine/limits.hpp"

namespace hmco::config {

using ValueType = hmco::FieldType;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// study.name names the default output file (<name>.h5 in the working directory), so it must be a
// plain file name: no '/', no "..", no hidden file, short enough for any file system.
// Agent names are held to the same length (engine/limits.hpp kMaxNameLength).
inline constexpr std::size_t kMaxStudyNameLength = limits::kMaxNameLength;

// Which scenario kinds know a key: all, or the one kind that registered it (its ScenarioKind value).
enum class Scope : int { kAll = -1 };
constexpr Scope scope_of(ScenarioKind kind) { return static_cast<Scope>(static_cast<int>(kind)); }

// One row: a described field and what the config layer reads of it.
struct KeySpec {
  std::string_view path;            // the field's key
  ValueType type = ValueType::kFloat;
  Scope scope = Scope::kAll;
  double lo = -kInf;                // the field's range, in the key's units (each value of a pair)
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;
  bool ordered = false;
  bool optional = false;            // no default is filled in
  bool sweepable = true;
  std::vector<std::string> choices; // kEnum / kNameList: the allowed names, in order
  std::string range_doc;            // the field's, {lo} and {hi} filled in
  std::string_view unit;
  std::string_view doc;             // the field's meaning
  const Field* field = nullptr;
  const OptionsGroup* group = nullptr;  // where a cell keeps it; nullptr for a [study] key (hmco::Study)
};

// The rows in the order `hmco keys` prints them: each section's shared keys, then the scenarios' keys
// of it (a scenario's `agents.*` keys other than init and bounds after agents.*.name).
const std::vector<KeySpec>& key_schema();

bool in_scope(const KeySpec& spec, ScenarioKind kind);
// The spec of a leaf key for this scenario kind, or nullptr.
const KeySpec* find_key(std::string_view schema_path, ScenarioKind kind);
// Any kind (to tell "unknown" from "belongs to another scenario kind").
const KeySpec* find_key_any(std::string_view schema_path);
// True when some key of this kind lies below `schema_path` (it names a table such as agents.*.init).
bool is_table_prefix(std::string_view schema_path, ScenarioKind kind);
bool is_table_prefix_any(std::string_view schema_path);

// The default of the key for `kind`, in engine units: its member's initialiser in a default cell and
// agent of the kind (hmco::default_cell, default_agent) or a default Study. nullopt for an optional
// key and for one whose default follows other keys (the field's default_doc says how).
std::optional<FieldValue> default_value(const KeySpec& spec, ScenarioKind kind);
// The default as the key table shows it: the TOML text ("0.85", "\"fixed\""), per kind where kinds
// differ ("a 50, b 120" for kinds a and b), or the field's words.
std::string default_text(const KeySpec& spec);
// "[0, 1)", "\"a\", \"b\"", … — the allowed values as the error messages and the docs show them.
std::string allowed_text(const KeySpec& spec);
// A range bound as people write it: 100000, 1e12, 0.5, -inf (shortest round-trip otherwise).
std::string bound_text(double v);
// "[0, 1)", "(0, inf)": the interval notation of allowed_text, for ranges outside the schema too.
std::string interval_text(double lo, double hi, bool lo_open, bool hi_open);
const char* type_name(ValueType t);
const char* kind_name(ScenarioKind kind);
// The kinds that know the key or table `schema_path` ("b", "a or b" for kinds a and b), for messages.
std::string owner_kinds_text(std::string_view schema_path);

// One row of the key table as `hmco keys` shows it (plain text; "agents.<name>.sigma" for agent
// keys; `meaning` starts with the scenario kind of a kind's key and ends "— not sweepable" for a
// key that cannot be swept). hmco.keys() returns these rows.
struct KeyRow {
  std::string key, type, unit, default_value, allowed, meaning;
};
std::vector<KeyRow> key_rows();

// The key table as Markdown (key, type, unit, default, allowed, meaning), for the README.
std::string describe_keys();

}  // namespace hmco::config
