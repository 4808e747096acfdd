#pragma once
// What the option descriptions (engine/fields.hpp) promise a study file, checked for any registered
// scenario: tests/studies runs them for the built-ins, tests/scenarios for the bandit. Every check
// iterates the descriptions, so a new key is covered by being described.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "engine/option_groups.hpp"
#include "engine/scenarios/registry.hpp"
#include "engine/study.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/key_schema.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/config/toml_fields.hpp"
#include "studies/config/toml_text.hpp"
#include "tests/engine/option_values.hpp"

namespace hmco::config::testing {

using hmco::testing::other_value;
using hmco::testing::same_value;
using hmco::testing::user_key;

inline std::string kind_study(ScenarioKind kind) {
  return "[scenario]\nkind = \"" + std::string(kind_name(kind)) + "\"\n";
}

// The members of an agent that its scenario's build_agent derives from the parameter layout (or,
// for the policy of a seesaw agent, always sets): copied from the built agent, the rest compared.
inline void copy_layout(const AgentOptions& from, AgentOptions* to) {
  to->learns = from.learns;
  to->fixed_kp = from.fixed_kp;
  to->fixed_kd = from.fixed_kd;
  to->init = from.init;
  to->lower = from.lower;
  to->upper = from.upper;
  to->param_names = from.param_names;
  to->param_units = from.param_units;
}

// Every kept field of `built` equals `expected`'s bit for bit (naming the first that does not), and
// the cells are equal as a whole.
inline void expect_same_cell(const CellOptions& built, const CellOptions& expected) {
  for (const OptionsGroup* g : options_of(expected.scenario)) {
    if (!g->kept) continue;
    const std::size_t agents = g->per_agent ? expected.agents.size() : 1;
    for (std::size_t i = 0; i < agents; ++i)
      for (const Field& f : g->fields) {
        const std::optional<FieldValue> a = get_option(built, f.key, i), b = get_option(expected, f.key, i);
        ASSERT_TRUE(a && b) << f.key;
        EXPECT_TRUE(same_value(*a, *b)) << f.key << " of agent " << i;
      }
  }
  // The rest as a whole. The scenario's box was compared field by field: a scenario may keep one
  // holding the defaults (the bandit always does) where a default cell has none.
  CellOptions rest = expected;
  rest.registered = built.registered;
  EXPECT_TRUE(built == rest) << "a member no description reads differs";
}

// A study stating only scenario.kind builds the default cell: each member's initialiser, with the
// registration's defaults of shared options — the defaults the key table shows, through the same
// writer and reader the study file's values take.
inline void expect_defaults_are_the_initialisers(ScenarioKind kind) {
  SCOPED_TRACE(kind_name(kind));
  const Study s = load_study_text(kind_study(kind), {}, "defaults.toml");
  ASSERT_EQ(s.cells.size(), 1u);
  const CellOptions& built = s.cells[0];
  ASSERT_EQ(built.agents.size(), 1u);
  CellOptions expected = default_cell(kind);
  expected.agents.push_back(default_agent(kind));
  if (!find_field(kind, "agents.*.policy")) expected.agents[0].policy = built.agents[0].policy;  // its layout's
  copy_layout(built.agents[0], &expected.agents[0]);
  expect_same_cell(built, expected);
  const Study defaults;
  EXPECT_EQ(s.seed, defaults.seed);
  EXPECT_EQ(s.streams, defaults.streams);
  EXPECT_EQ(s.replicates, defaults.replicates);
  EXPECT_EQ(s.description, defaults.description);
  // The key table's default of each key reads back as the initialiser.
  for (const KeySpec& spec : key_schema()) {
    if (!in_scope(spec, kind)) continue;
    const std::optional<FieldValue> value = default_value(spec, kind);
    if (!value) continue;
    const toml::table written = toml_value(*spec.field, *value);
    EXPECT_TRUE(same_value(*spec.field, field_value(*spec.field, *written.get("v")), *value)) << spec.path;
  }
}

// Every field of every group of `kind`, struct → TOML → struct: each field changed from its
// default, written by the writer, read back by the reader, equal bit for bit.
inline void expect_structs_round_trip(ScenarioKind kind) {
  SCOPED_TRACE(kind_name(kind));
  const CellOptions cell = default_cell(kind);
  const AgentOptions agent = default_agent(kind);
  for (const OptionsGroup* g : options_of(kind)) {
    for (const Field& f : g->fields) {
      const FieldValue before = f.get(g->in(cell, agent));
      const FieldValue changed = other_value(f, before);
      ASSERT_FALSE(same_value(before, changed)) << f.key;
      toml::table root;
      if (g->per_agent) root.insert_or_assign("agents", toml::array{toml::table{{"name", "machine"}}});
      const toml::table written = toml_value(f, changed);
      set_at(root, user_path(f, "agents.machine"), *written.get("v"));
      // A changed agent name renames the agent the key is read below.
      const std::string agent = f.key == "agents.*.name" ? "agents." + std::get<std::string>(changed) : "agents.machine";
      const toml::node* node = node_at(root, user_path(f, agent));
      ASSERT_NE(node, nullptr) << f.key;
      const FieldValue read = field_value(f, *node);
      EXPECT_TRUE(same_value(f, read, changed)) << f.key << " = " << toml_value_text(*written.get("v"));
    }
  }
}

// A cell with every option it keeps changed, written as a study file by the writer and loaded,
// builds that cell: every key reaches its member, none is left at a default.
inline void expect_cell_round_trips(ScenarioKind kind) {
  SCOPED_TRACE(kind_name(kind));
  CellOptions expected = default_cell(kind);
  expected.agents.push_back(default_agent(kind));
  for (const OptionsGroup* g : options_of(kind)) {
    if (!g->kept) continue;
    for (const Field& f : g->fields) {
      if (f.key == "scenario.kind" || f.key == "agents.*.name") continue;  // what the file is about
      ASSERT_TRUE(set_option(&expected, f.key, other_value(f, *get_option(expected, f.key)))) << f.key;
    }
  }
  toml::table root;
  root.insert_or_assign("agents", toml::array{toml::table{{"name", expected.agents[0].name}}});
  const std::string agent = "agents." + expected.agents[0].name;
  for (const OptionsGroup* g : options_of(kind))
    if (g->kept) write_fields(root, g->fields, agent, g->in(expected, expected.agents[0]));
  // The resolved config's own printer (the text a result file stores), then the loader.
  const std::string text = config_text(root, kind);
  Study s;
  try {
    s = load_study_text(text, {}, "changed.toml");
  } catch (const ConfigError& e) {
    FAIL() << e.what() << "\n" << text;
  }
  ASSERT_EQ(s.cells.size(), 1u);
  const CellOptions& built = s.cells[0];
  if (!find_field(kind, "agents.*.policy")) expected.agents[0].policy = built.agents[0].policy;
  copy_layout(built.agents[0], &expected.agents[0]);
  expect_same_cell(built, expected);
}

// A value one step past a bound, in the key's units: one ulp for a float, 1 for an integer.
inline double one_past(const KeySpec& spec, double bound, double away) {
  return spec.type == ValueType::kInt ? bound + (away > bound ? 1 : -1) : std::nextafter(bound, away);
}

inline std::string number_text(const KeySpec& spec, double x) {
  return spec.type == ValueType::kInt ? std::to_string(static_cast<long long>(x)) : float_literal(x);
}

// Every numeric key of `kind` with a finite bound: one past it (and an open bound itself) is rejected
// naming the key, the value and the allowed range as `hmco keys` shows it; a closed bound meets the
// range.
inline void expect_one_past_each_bound_is_rejected(ScenarioKind kind) {
  SCOPED_TRACE(kind_name(kind));
  int checked = 0;
  for (const KeySpec& spec : key_schema()) {
    if (!in_scope(spec, kind)) continue;
    const bool pair = spec.type == ValueType::kNumberPair;
    if (spec.type != ValueType::kInt && spec.type != ValueType::kFloat && !pair) continue;
    const std::string key = user_key(spec.path);
    for (const auto& [bound, away, open] :
         {std::tuple{spec.lo, -kInf, spec.lo_open}, std::tuple{spec.hi, kInf, spec.hi_open}}) {
      if (!std::isfinite(bound)) continue;
      if (spec.type == ValueType::kInt && std::fabs(bound) >= 0x1p63) continue;  // past it is no TOML integer
      ++checked;
      const auto text_of = [&](double x) {
        const std::string t = number_text(spec, x);
        return pair ? "[" + t + ", " + t + "]" : t;
      };
      std::vector<std::string> rejected{text_of(one_past(spec, bound, away))};
      if (open) rejected.push_back(text_of(bound));
      for (const std::string& value : rejected) {
        try {
          load_study_text(kind_study(kind), {key + "=" + value}, "bounds.toml");
          ADD_FAILURE() << key << " = " << value << " was accepted";
        } catch (const ConfigError& e) {
          EXPECT_EQ(e.key(), key);
          EXPECT_EQ(e.message(), key + " = " + value + " is out of range: allowed " + allowed_text(spec));
        }
      }
      if (open) continue;
      try {
        load_study_text(kind_study(kind), {key + "=" + text_of(bound)}, "bounds.toml");
      } catch (const ConfigError& e) {  // another rule may still name the key (n_min = 1e7 > n_max)
        EXPECT_EQ(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_GT(checked, 0);
}

// `hmco keys` lists every described field exactly once, with its kind for a scenario's own key.
inline void expect_key_table_lists_every_key_once() {
  std::multiset<std::pair<std::string, std::string>> described;  // (key, kind or "")
  const auto add = [&](std::span<const Field> fields, std::string_view kind) {
    for (const Field& f : fields) {
      std::string key(f.key);
      if (key.rfind("agents.*.", 0) == 0) key = "agents.<name>." + key.substr(9);
      described.insert({key, std::string(kind)});
    }
  };
  add(study_fields().fields(), "");
  for (const OptionsGroup& g : shared_options()) add(g.fields, "");
  for (const ScenarioRegistration& r : scenarios())
    for (const OptionsGroup& g : r.options) add(g.fields, r.name);

  std::multiset<std::pair<std::string, std::string>> listed;
  std::istringstream md(describe_keys());
  std::string line;
  std::getline(md, line);
  EXPECT_EQ(line, "| key | type | unit | default | allowed | meaning |");
  std::getline(md, line);
  while (std::getline(md, line)) {
    ASSERT_EQ(line.rfind("| `", 0), 0u) << line;
    const std::string key = line.substr(3, line.find('`', 3) - 3);
    std::string kind;
    for (const ScenarioRegistration& r : scenarios())
      if (line.find("| (" + std::string(r.name) + ") ") != std::string::npos) kind = r.name;
    listed.insert({key, kind});
  }
  EXPECT_EQ(listed, described);
  for (const auto& entry : described)
    EXPECT_EQ(described.count(entry), 1u) << entry.first << " (" << entry.second << ") is described twice";
}

}  // namespace hmco::config::testing
