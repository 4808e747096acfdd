#include "studies/config/study_shape.hpp"

#include <toml++/toml.h>

#include "engine/option_groups.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/design_config.hpp"
#include "studies/config/grid.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/config/toml_text.hpp"

namespace hmco::config {
namespace {

constexpr auto kNoScenario = static_cast<ScenarioKind>(-1);  // the shared keys' descriptions only

const toml::node& at(const toml::table& root, const std::string& key) {
  const toml::node* n = node_at(root, key);
  if (!n) throw ConfigError(key, key + " is missing (a resolved config states every key)");
  return *n;
}

std::string text(const toml::node& n, const std::string& key) {
  if (const auto* s = n.as_string()) return s->get();
  throw ConfigError(key, key + " = " + toml_value_text(n) + " is not a string");
}

bool boolean(const toml::node& n, const std::string& key) {
  if (const auto* b = n.as_boolean()) return b->get();
  throw ConfigError(key, key + " = " + toml_value_text(n) + " is not true or false");
}

// An integer, within the range of its shared field's description where it has one.
std::int64_t integer(const toml::node& n, const std::string& key, double lo = -1e300) {
  const auto* i = n.as_integer();
  if (!i) throw ConfigError(key, key + " = " + toml_value_text(n) + " is not an integer");
  Interval range{lo, 1e300};
  if (const Field* f = find_field(kNoScenario, key)) range = f->range;
  const double v = static_cast<double>(i->get());
  if (!range.contains(v))
    throw ConfigError(key, key + " = " + toml_value_text(n) + " is out of range: allowed " + interval_text(range));
  return i->get();
}

std::string label_of(const toml::node& v) {  // as grid.cpp stores a text axis value
  if (const auto* s = v.as_string()) return s->get();
  return toml_value_text(v);
}

// The keys whose per-cell values shape the traces (Study::max_trace_rows, max_episode_rows).
void set_learning(const std::string& key, const toml::node& v, LearningOptions* l) {
  if (key == "learning.max_updates") l->max_updates = static_cast<int>(integer(v, key));
  else if (key == "learning.max_episodes") l->max_episodes = integer(v, key);
  else if (key == "learning.n_max") l->n_max = static_cast<int>(integer(v, key));
  else if (key == "learning.sync") l->sync = boolean(v, key);
  else if (key == "learning.update_on_nmax") l->update_on_nmax = boolean(v, key);
}
constexpr const char* kLearningKeys[] = {"learning.max_updates", "learning.max_episodes", "learning.n_max",
                                         "learning.sync", "learning.update_on_nmax"};

}  // namespace

Study study_shape(const std::string& config_toml, const std::vector<std::string>& param_names,
                  const std::vector<std::string>& param_units, const std::string& source_name) {
  const toml::table root = parse_toml(config_toml, source_name);
  Study s;
  s.resolved_toml = config_toml;
  s.name = text(at(root, "study.name"), "study.name");
  s.seed = static_cast<std::uint64_t>(integer(at(root, "study.seed"), "study.seed", 0));
  s.replicates = static_cast<int>(integer(at(root, "study.replicates"), "study.replicates", 1));
  const std::string streams = text(at(root, "study.streams"), "study.streams");
  if (!parse(streams, &s.streams))
    throw ConfigError("study.streams", "study.streams = \"" + streams + "\" is not a stream layout");

  // The agents, each with its run of the parameter layout.
  CellOptions base;
  const toml::array* agents = root["agents"].as_array();
  if (!agents || agents->empty()) throw ConfigError("agents", "agents is missing or empty (a resolved config states them)");
  if (param_names.size() != param_units.size())
    throw ConfigError("agents", "param_name and param_units differ in length");
  std::size_t h = 0;
  for (const toml::node& a : *agents) {
    const toml::table* t = a.as_table();
    if (!t) throw ConfigError("agents", "agents holds a value that is not an agent table");
    AgentOptions agent;
    agent.name = text(at(*t, "name"), "agents.name");
    const std::string prefix = agent.name + ".";
    for (; h < param_names.size() && param_names[h].size() > prefix.size() &&
           param_names[h].compare(0, prefix.size(), prefix) == 0;
         ++h) {
      agent.param_names.push_back(param_names[h].substr(prefix.size()));
      agent.param_units.push_back(param_units[h]);
      agent.init.push_back(0.0);
    }
    if (agent.init.empty())
      throw ConfigError("agents", "the parameters (param_name) are not <agent>.<parameter> of the agents in [[agents]] "
                                  "order: none for agent \"" + agent.name + "\"");
    base.agents.push_back(std::move(agent));
  }
  if (h != param_names.size())
    throw ConfigError("agents", "the parameters (param_name) are not <agent>.<parameter> of the agents in [[agents]] "
                                "order: \"" + param_names[h] + "\" belongs to none");
  for (const char* key : kLearningKeys) set_learning(key, at(root, key), &base.learning);
  base.record_episodes = boolean(at(root, "record.episodes"), "record.episodes");

  // The grid: axes in key order, first slowest.
  std::vector<AxisDef> defs;
  std::vector<const toml::array*> values;
  if (const toml::node* sweep = root.get("sweep")) {
    const toml::table* t = sweep->as_table();
    if (!t) throw ConfigError("sweep", "sweep is not a table");
    for (const auto& [key, v] : *t) {
      const toml::array* list = v.as_array();
      const std::string k(key.str());
      if (!list || list->empty()) throw ConfigError("sweep." + k, "sweep." + k + " is not a non-empty array");
      defs.push_back({k, nullptr, list});
      values.push_back(list);
    }
  }
  // The design's factors after the sweep axes, all indexed by the design point (grid.cpp).
  std::vector<std::string> sweep_keys;
  for (const AxisDef& d : defs) sweep_keys.push_back(d.key);
  const std::optional<DesignConfig> design = read_design(root, std::nullopt, sweep_keys);
  const bool has_factors = design && !design->factors.empty();
  const std::int64_t points = has_factors ? design->points : 1;
  const std::vector<toml::array> factor_values = has_factors ? design_values(*design) : std::vector<toml::array>{};
  const std::size_t n_sweep = defs.size();
  for (std::size_t j = 0; j < factor_values.size(); ++j) {
    defs.push_back({design->factors[j].key, nullptr, &factor_values[j]});
    values.push_back(&factor_values[j]);
  }
  if (has_factors) s.design = study_design(*design, n_sweep);
  const std::vector<std::string> variables = axis_variables(defs);
  std::int64_t cells = points;
  for (std::size_t i = 0; i < defs.size(); ++i) {
    SweepAxis axis;
    axis.key = defs[i].key;
    axis.variable = variables[i];
    for (const toml::node& v : *values[i]) axis.numeric = axis.numeric && (v.is_integer() || v.is_floating_point());
    for (const toml::node& v : *values[i]) {
      if (axis.numeric) axis.numbers.push_back(v.value<double>().value_or(0.0));
      axis.labels.push_back(label_of(v));
    }
    if (i < n_sweep) cells *= static_cast<std::int64_t>(values[i]->size());
    if (cells > kMaxCells)
      throw ConfigError("sweep", "sweep expands to more than " + std::to_string(kMaxCells) + " cells");
    s.axes.push_back(std::move(axis));
  }
  for (std::int64_t c = 0; c < cells; ++c) {
    std::vector<int> index(defs.size());
    const auto point = static_cast<int>(c % points);  // the design point moves fastest
    for (std::size_t i = n_sweep; i < defs.size(); ++i) index[i] = point;
    std::int64_t rest = c / points;
    for (std::size_t i = n_sweep; i-- > 0;) {  // last sweep axis fastest
      const auto n = static_cast<std::int64_t>(values[i]->size());
      index[i] = static_cast<int>(rest % n);
      rest /= n;
    }
    CellOptions cell = base;
    for (std::size_t i = 0; i < defs.size(); ++i)
      set_learning(defs[i].key, *values[i]->get(static_cast<std::size_t>(index[i])), &cell.learning);
    s.cells.push_back(std::move(cell));
    s.cell_index.push_back(std::move(index));
  }
  return s;
}

}  // namespace hmco::config
