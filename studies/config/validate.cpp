#include "studies/config/validate.hpp"

#include <algorithm>
#include <map>

#include "engine/limits.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/config/toml_fields.hpp"
#include "studies/config/toml_text.hpp"
#include "studies/config/toml_values.hpp"
#include "studies/config/value_check.hpp"
#include "engine/scenarios/registry.hpp"

namespace hmco::config {

namespace {

constexpr std::string_view kSections[] = {"study", "scenario", "agents", "learning", "human", "record", "sweep", "design"};

void check_top_level(const toml::table& root) {
  for (auto&& [k, v] : root) {
    const std::string key(k.str());
    if (std::find(std::begin(kSections), std::end(kSections), key) == std::end(kSections)) {
      throw ConfigError(key, key + " is not a known key: allowed top-level sections [study], [scenario], "
                                   "[[agents]], [learning], [human], [record], [sweep], [design]");
    }
    if (key == "agents") {
      const toml::array* a = v.as_array();
      if (!a || !a->is_array_of_tables()) {
        throw ConfigError(key, "agents must be an array of tables, written [[agents]] (got " + toml_value_text(v) +
                                   ")");
      }
      if (a->empty()) throw ConfigError(key, "agents is empty: give at least one [[agents]] table");
    } else if (!v.is_table()) {
      throw ConfigError(key, key + " must be a table, written [" + key + "] (got " + toml_value_text(v) + ")");
    }
  }
}

// Keys allowed directly in the table at `schema_prefix`, for the "unknown key" message.
std::string allowed_children(std::string_view schema_prefix, ScenarioKind kind) {
  std::vector<std::string> names;
  const std::string prefix = std::string(schema_prefix) + ".";
  for (const KeySpec& s : key_schema()) {
    if (!in_scope(s, kind) || s.path.substr(0, prefix.size()) != prefix) continue;
    std::string child(s.path.substr(prefix.size()));
    child = child.substr(0, child.find('.'));
    if (std::find(names.begin(), names.end(), child) == names.end()) names.push_back(child);
  }
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void walk(const toml::table& tbl, const std::string& key_prefix, const std::string& schema_prefix,
          ScenarioKind kind) {
  for (auto&& [k, v] : tbl) {
    const std::string key = key_prefix + "." + std::string(k.str());
    const std::string skey = schema_prefix + "." + std::string(k.str());
    if (const KeySpec* spec = find_key(skey, kind)) {
      check_value(*spec, v, key);
    } else if (is_table_prefix(skey, kind)) {
      if (!v.is_table()) {
        throw ConfigError(key, key + " must be a table (e.g. " + std::string(k.str()) + " = { " +
                                   allowed_children(skey, kind) + " = ... }), got " + toml_value_text(v));
      }
      walk(*v.as_table(), key, skey, kind);
    } else if (find_key_any(skey) || is_table_prefix_any(skey)) {
      throw ConfigError(key, key + " is a " + owner_kinds_text(skey) + " key, unknown in a " + kind_name(kind) +
                                 " study (scenario.kind = \"" + kind_name(kind) + "\")");
    } else {
      throw ConfigError(key, key + " is not a known key: allowed keys here are " +
                                 allowed_children(schema_prefix, kind));
    }
  }
}

std::string agent_key(const toml::table& agent, std::size_t index) {
  if (auto n = agent["name"].value<std::string>()) return "agents." + *n;
  return "agents[" + std::to_string(index) + "]";
}

}  // namespace

void normalize_agents(toml::table& root) {
  check_top_level(root);
  if (!root.contains("agents")) {
    toml::array agents;
    agents.push_back(toml::table{{"name", AgentOptions{}.name}});
    root.insert_or_assign("agents", std::move(agents));
  }
  toml::array& agents = *root["agents"].as_array();
  if (agents.size() > static_cast<std::size_t>(limits::kMaxAgents)) {  // before any per-agent work
    throw ConfigError("agents", "agents: " + std::to_string(agents.size()) + " agents: allowed at most " +
                                    std::to_string(limits::kMaxAgents));
  }
  const KeySpec& name_spec = *find_key_any("agents.*.name");
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    toml::table& a = *agents.get(i)->as_table();
    const std::string first = AgentOptions{}.name;  // "machine", then "machine2", …
    if (!a.contains("name")) a.insert_or_assign("name", i == 0 ? first : first + std::to_string(i + 1));
    check_value(name_spec, *a.get("name"), "agents[" + std::to_string(i) + "].name");
    const std::string name = *a["name"].value<std::string>();
    if (auto [it, fresh] = seen.emplace(name, i); !fresh) {
      throw ConfigError("agents." + name + ".name", "agents." + name + ".name: duplicate agent name \"" + name +
                                                        "\" (agents[" + std::to_string(it->second) + "] and agents[" +
                                                        std::to_string(i) + "]); names must be unique");
    }
  }
}

ScenarioKind scenario_kind(const toml::table& root) {
  const toml::node* kind = node_at(root, "scenario.kind");
  const KeySpec& spec = *find_key_any("scenario.kind");
  if (!kind) throw ConfigError("scenario.kind", "scenario.kind is required: allowed " + allowed_text(spec));
  try {
    check_value(spec, *kind, "scenario.kind");
  } catch (const ConfigError& e) {  // a name not registered may be a plugin's (studies/cli/plugins.hpp)
    if (!kind->is_string()) throw;
    throw ConfigError("scenario.kind", e.message() +
                                           " (a scenario from a plugin needs it loaded: --plugin PATH or HMCO_PLUGINS)");
  }
  ScenarioKind out{};
  if (!parse(kind->as_string()->get(), &out))  // check_value accepted it: the choices are the table's
    throw ConfigError("scenario.kind", "scenario.kind: internal error, the choices and the name table disagree");
  return out;
}

void validate_tree(const toml::table& root, ScenarioKind kind) {
  check_top_level(root);
  for (const char* section : {"study", "scenario", "learning", "human", "record"})
    if (const toml::table* t = root[section].as_table()) walk(*t, section, section, kind);

  // The first broken rule in file order is the one reported: an agent's keys, or the scenario's
  // study-file rules over the agents up to it. Those rules are checked once over the agents before
  // the first agent whose keys are bad, or over all of them (a rule broken among agents 0..i is found
  // at agent i either way, since they scan in file order); once per agent made A agents cost O(A²).
  const ScenarioRegistration* scenario = find_scenario(kind);
  const TomlValues values(root);
  const toml::array& agents = *root["agents"].as_array();
  std::vector<std::string> prefixes;
  const auto check_rules = [&] {
    if (!scenario || !scenario->check_config) return;
    if (std::optional<OptionViolation> v = scenario->check_config(values, prefixes)) throw ConfigError(v->key, v->message);
  };
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const toml::table& a = *agents.get(i)->as_table();
    const std::string prefix = agent_key(a, i);
    try {
      walk(a, prefix, "agents.*", kind);
    } catch (const ConfigError&) {
      check_rules();  // a rule broken by an earlier agent comes first
      throw;
    }
    prefixes.push_back(prefix);
  }
  check_rules();
}

std::vector<AxisDef> validate_sweep(const toml::table& root, ScenarioKind kind, const std::atomic<bool>* stop) {
  std::vector<AxisDef> axes;
  const toml::table* sweep = root["sweep"].as_table();
  if (!sweep) return axes;
  if (sweep->size() > static_cast<std::size_t>(limits::kMaxSweepAxes)) {
    throw ConfigError("sweep", "sweep has " + std::to_string(sweep->size()) + " axes: allowed at most " +
                                   std::to_string(limits::kMaxSweepAxes));
  }
  for (auto&& [k, v] : *sweep) {
    const std::string key(k.str());
    const std::string where = "sweep." + toml_key_text(key);
    const std::vector<std::string> parts = split_path(key);
    if (parts[0] == "agents" && parts.size() >= 3 && !find_agent(root, parts[1])) {
      throw ConfigError(key, where + ": " + key + " names no agent \"" + parts[1] + "\" (agents: " +
                                 agent_names_text(root) + ")");
    }
    const std::string skey = schema_path(key);
    const KeySpec* spec = find_key(skey, kind);
    if (!spec) {
      if (find_key_any(skey)) {
        throw ConfigError(key, where + ": " + key + " is not a key of a " + kind_name(kind) + " study");
      }
      throw ConfigError(key, where + ": " + key + " is not a known key, so it cannot be a sweep axis");
    }
    if (!spec->sweepable) {
      const bool study_level = key.rfind("study.", 0) == 0 || key.rfind("record.", 0) == 0;
      throw ConfigError(key, where + ": " + key + " cannot be swept: " +
                                 (study_level ? "it is a study-level setting, the same for all cells"
                                              : "it fixes the scenario kind or the parameter layout, which all "
                                                "cells must share"));
    }
    const toml::array* values = v.as_array();
    if (!values) throw ConfigError(key, where + " must be an array of values, got " + toml_value_text(v));
    if (values->empty()) throw ConfigError(key, where + " is an empty sweep axis: give at least one value");
    for (std::size_t i = 0; i < values->size(); ++i) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed))
        throw LoadInterrupted("interrupted while checking the sweep (" + where + " value #" + std::to_string(i + 1) +
                              " of " + std::to_string(values->size()) + ")");
      try {
        check_value(*spec, *values->get(i), key);
      } catch (const ConfigError& e) {
        throw ConfigError(key, where + " value #" + std::to_string(i + 1) + ": " + e.message());
      }
    }
    axes.push_back({key, spec, values});
  }
  return axes;
}

void fill_defaults(toml::table& root, ScenarioKind kind, const std::string& default_name) {
  if (!node_at(root, "study.name")) set_at(root, "study.name", toml::value<std::string>(default_name));
  const toml::array& agents = *root["agents"].as_array();
  for (const KeySpec& s : key_schema()) {
    if (!in_scope(s, kind)) continue;
    const std::optional<FieldValue> default_of = default_value(s, kind);
    if (!default_of) continue;
    const toml::table default_toml = toml_value(*s.field, *default_of);
    const toml::node& value = *default_toml.get("v");
    std::vector<std::string> paths;
    if (s.path.rfind("agents.*.", 0) == 0) {
      for (const toml::node& a : agents)
        paths.push_back("agents." + *(*a.as_table())["name"].value<std::string>() + "." +
                        std::string(s.path.substr(9)));
    } else {
      paths.emplace_back(s.path);
    }
    for (const std::string& p : paths)
      if (!node_at(root, p)) set_at(root, p, value);
  }
}

std::vector<std::string> fill_derived_defaults(toml::table& root, ScenarioKind kind,
                                               const std::set<std::string>& swept) {
  std::vector<std::string> written;
  if (const ScenarioRegistration* scenario = find_scenario(kind); scenario && scenario->derive_defaults) {
    TomlValues values(root);
    scenario->derive_defaults(values, swept);
    written = values.written();
  }
  for (const toml::node& a : *root["agents"].as_array()) {
    const std::string prefix = "agents." + *(*a.as_table())["name"].value<std::string>();
    if (!node_at(root, prefix + ".sigma_min") && !swept.count(prefix + ".sigma")) {
      const double sigma = number_of(*node_at(root, prefix + ".sigma"));
      set_at(root, prefix + ".sigma_min", toml::value<double>(std::min(AgentOptions{}.sigma_min, sigma)));
      written.push_back(prefix + ".sigma_min");
    }
  }
  return written;
}

}  // namespace hmco::config
