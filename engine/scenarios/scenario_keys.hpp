#pragma once
// One row of the study-file key schema, as plain data, so that a scenario's registration
// (engine/scenarios/registry.hpp) can declare its own keys next to its code. The config layer
// (studies/config/key_schema.hpp) assembles the shared rows and every registered scenario's rows into
// one table; parsing, validation, --set, sweeps, defaults and `hmco keys` read that table.
//
// Paths are dotted; agent keys use `*` for the agent's name ("agents.*.sigma").
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/options.hpp"

namespace hmco {

enum class ValueType {
  kInt,         // TOML integer (10.0 is rejected)
  kFloat,       // TOML float or integer, finite
  kBool,
  kEnum,        // string from `choices`
  kName,        // identifier [A-Za-z_][A-Za-z0-9_]*
  kFileName,    // plain file name: [A-Za-z0-9_.-], not starting with '.', 1 to kMaxStudyNameLength chars
  kText,        // free string
  kNumberPair,  // [a, b] of numbers, each within [lo, hi] (not NaN); `ordered`: a ≤ b
  kGainList,    // non-empty array of unique strings from `choices`
};

// Which scenario kinds know a key: all, or the one kind that registered it (its ScenarioKind value).
enum class Scope : int { kAll = -1, kJoystick = static_cast<int>(ScenarioKind::kJoystick),
                         kSeesaw = static_cast<int>(ScenarioKind::kSeesaw) };
constexpr Scope scope_of(ScenarioKind kind) { return static_cast<Scope>(static_cast<int>(kind)); }

// A shared key's default for one scenario kind where it differs from KeySpec::def.
struct KindDefault {
  ScenarioKind kind{};
  std::string_view literal;         // a TOML literal
};

struct KeySpec {
  std::string_view path;            // "learning.gamma", "agents.*.init.kd"
  ValueType type = ValueType::kFloat;
  Scope scope = Scope::kAll;
  double lo = -std::numeric_limits<double>::infinity();  // numeric range (ints too); open ends per flag.
  double hi = std::numeric_limits<double>::infinity();   // CellOptions keys take it from hmco::option_ranges
  bool lo_open = false;
  bool hi_open = false;
  bool ordered = false;             // kNumberPair: first ≤ second
  std::string_view choices;         // kEnum / kGainList: "a|b|c", from the enum's name table (choices_of)
  std::string_view def;             // default as a TOML literal (every kind unless kind_defaults says); empty = none
  std::string_view def_seesaw;      // the seesaw's entry of kind_defaults, under its earlier name (tests read it)
  std::string_view def_doc;         // default in words where it is derived or absent
  std::string_view range_doc;       // allowed range in words where it depends on other keys; may say {lo}, {hi}
  bool sweepable = true;            // may be a [sweep] axis (does not change layout or study-level)
  std::string_view doc;             // meaning, and where the default comes from
  std::vector<KindDefault> kind_defaults;  // filled from the registrations' `defaults`
};

// Text that a string_view of a KeySpec may point into: kept for the life of the process. Called
// while the registry and the key schema build their tables (each once, under its static's guard).
std::string_view intern(std::string text);

// "a|b|c": the allowed choices of an enum key, from the enum's name table (engine/options.hpp) ...
template <NamedEnum E>
std::string_view choices_of() {
  std::string out;
  for (const EnumName<E>& n : enum_names(E{})) {
    if (!out.empty()) out += '|';  // appended, not "|" + …: GCC 12 raises a false -Wrestrict on the latter
    out += n.name;
  }
  return intern(std::move(out));
}

// ... or from the values a key allows of a larger enum (seesaw start modes, joystick policies).
template <NamedEnum E>
std::string_view choices_of(std::span<const E> allowed) {
  std::string out;
  for (E e : allowed) {
    if (!out.empty()) out += '|';
    out += to_string(e);
  }
  return intern(std::move(out));
}

}  // namespace hmco
