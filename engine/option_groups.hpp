#pragma once
// Where a cell keeps each described options struct (engine/fields.hpp): a member of CellOptions, the
// cell's agent, the scenario's box (CellOptions::registered), or nowhere (a parameter layout that the
// study file states and the registration's build_agent turns into AgentOptions' init and box). With
// it, code that knows only a config key reads and sets the option: the range and choice rules
// (hmco::find_violation), the defaults of the key table and of the study-file reader, embedding code
// and the tests. The shared structs' groups are shared_options(); a scenario lists its own in its
// registration (engine/scenarios/registry.hpp).
#include <cstddef>
#include <cstdlib>
#include <optional>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "engine/options.hpp"

namespace hmco {

struct OptionsGroup {
  std::span<const Field> fields;
  bool per_agent = false;  // agents.* fields: each agent holds its own
  bool kept = true;        // false: a parameter layout the cell does not keep (its rules are the layout's)
  // The struct as `cell` holds it (`agent`: the agent of per_agent fields); the struct's default
  // when the cell holds none (a cell keeps a scenario's box only when it differs, or not at all).
  const void* (*in)(const CellOptions& cell, const AgentOptions& agent) = nullptr;
  // Sets one of `fields` in `cell` (`agent`): false for a group the cell does not keep, or a value
  // the field's setter refuses.
  bool (*set)(CellOptions& cell, AgentOptions& agent, const Field& field, const FieldValue& value) = nullptr;
};

namespace group_detail {

// True when every key is an agent's (agents.*), false when none is; a group mixing both aborts.
inline bool agent_keys(std::span<const Field> fields) {
  std::size_t agent = 0;
  for (const Field& f : fields) agent += f.key.rfind("agents.*.", 0) == 0;
  if (agent != 0 && agent != fields.size()) std::abort();  // a programming error in a description
  return agent != 0;
}

}  // namespace group_detail

// A struct that is the member `Member` of CellOptions (&CellOptions::learning).
template <auto Member, class T>
OptionsGroup member_group(const FieldList<T>& fields) {
  static_assert(std::is_same_v<decltype(Member), T CellOptions::*>);
  OptionsGroup g;
  g.fields = fields.fields();
  g.per_agent = group_detail::agent_keys(g.fields);
  g.in = [](const CellOptions& c, const AgentOptions&) -> const void* { return &(c.*Member); };
  g.set = [](CellOptions& c, AgentOptions&, const Field& f, const FieldValue& v) { return f.set(&(c.*Member), v); };
  return g;
}

// The cell itself (scenario.kind, record.episodes).
inline OptionsGroup cell_group(const FieldList<CellOptions>& fields) {
  OptionsGroup g;
  g.fields = fields.fields();
  g.in = [](const CellOptions& c, const AgentOptions&) -> const void* { return &c; };
  g.set = [](CellOptions& c, AgentOptions&, const Field& f, const FieldValue& v) { return f.set(&c, v); };
  return g;
}

// The agent (agents.* fields of AgentOptions).
inline OptionsGroup agent_group(const FieldList<AgentOptions>& fields) {
  OptionsGroup g;
  g.fields = fields.fields();
  g.per_agent = true;
  g.in = [](const CellOptions&, const AgentOptions& a) -> const void* { return &a; };
  g.set = [](CellOptions&, AgentOptions& a, const Field& f, const FieldValue& v) { return f.set(&a, v); };
  return g;
}

// A scenario's own struct in CellOptions::registered; a cell without one reads as T{}. Setting a
// field stores a changed copy.
template <class T>
OptionsGroup registered_group(const FieldList<T>& fields) {
  OptionsGroup g;
  g.fields = fields.fields();
  g.per_agent = group_detail::agent_keys(g.fields);
  g.in = [](const CellOptions& c, const AgentOptions&) -> const void* {
    static const T kDefault{};
    const T* held = c.registered.get<T>();
    return held ? held : &kDefault;
  };
  g.set = [](CellOptions& c, AgentOptions&, const Field& f, const FieldValue& v) {
    const T* held = c.registered.get<T>();
    T changed = held ? *held : T{};
    if (!f.set(&changed, v)) return false;
    c.registered.set(std::move(changed));
    return true;
  };
  return g;
}

// A struct the study file states but the cell does not keep (a parameter layout): it reads as T{}.
template <class T>
OptionsGroup layout_group(const FieldList<T>& fields) {
  OptionsGroup g;
  g.fields = fields.fields();
  g.per_agent = group_detail::agent_keys(g.fields);
  g.kept = false;
  g.in = [](const CellOptions&, const AgentOptions&) -> const void* {
    static const T kDefault{};
    return &kDefault;
  };
  g.set = [](CellOptions&, AgentOptions&, const Field&, const FieldValue&) { return false; };
  return g;
}

// The groups of the shared structs: the cell's own fields, LearningOptions, AgentOptions.
std::span<const OptionsGroup> shared_options();

// Every group a cell of `kind` has: the shared ones, then its registration's (none for an
// unregistered kind), in the order `hmco keys` lists their fields within a section.
std::vector<const OptionsGroup*> options_of(ScenarioKind kind);

// The field of config key `key` ("learning.gamma", "agents.*.init.kd") in a cell of `kind`, or nullptr.
const Field* find_field(ScenarioKind kind, std::string_view key);

// The cell (without agents) and the agent that a study file stating only scenario.kind describes:
// the structs' initialisers, with the registration's defaults of shared options (a longer
// horizon) applied.
CellOptions default_cell(ScenarioKind kind);
AgentOptions default_agent(ScenarioKind kind);

// The option of config key `key` in `cell`, in engine units (agents.* keys: of agents[agent]), or
// nullopt for a key the cell's kind does not have or an agent it does not have.
std::optional<FieldValue> get_option(const CellOptions& cell, std::string_view key, std::size_t agent = 0);
// Sets it: false for such a key, a parameter layout's key, or a value the field refuses.
bool set_option(CellOptions* cell, std::string_view key, const FieldValue& value, std::size_t agent = 0);

}  // namespace hmco
