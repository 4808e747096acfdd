#include "studies/config/cell_builder.hpp"

#include <algorithm>

#include "engine/scenarios/registry.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/toml_text.hpp"
#include "studies/config/toml_values.hpp"
#include "studies/config/value_check.hpp"

namespace hmco::config {

namespace {

// Readers for a validated, defaults-filled tree: the keys exist and have the right type.
const toml::node& at(const toml::table& t, const std::string& path) {
  const toml::node* n = node_at(t, path);
  if (!n) throw ConfigError(path, path + " is missing (internal: defaults not filled)");
  return *n;
}
double num(const toml::table& t, const std::string& path) { return number_of(at(t, path)); }
std::int64_t integer(const toml::table& t, const std::string& path) { return at(t, path).as_integer()->get(); }
bool boolean(const toml::table& t, const std::string& path) { return at(t, path).as_boolean()->get(); }
std::string text(const toml::table& t, const std::string& path) { return at(t, path).as_string()->get(); }

// An enum key by its name table (engine/options.hpp). The tree is validated, so an unknown name is
// an internal error, never a silent fall-through to some value.
template <NamedEnum E>
E enum_value(const toml::table& t, const std::string& path) {
  const std::string name = text(t, path);
  E value{};
  if (!parse(name, &value))
    throw ConfigError(path, path + " = \"" + shown(name) + "\" is not an allowed value (internal: not validated)");
  return value;
}

void learning_options(const toml::table& t, LearningOptions* l) {
  l->horizon = static_cast<int>(integer(t, "scenario.horizon"));
  l->dt = num(t, "scenario.dt");
  l->gamma = num(t, "learning.gamma");
  l->return_kind = enum_value<ReturnKind>(t, "learning.return");
  l->alpha0 = num(t, "learning.alpha0");
  l->alpha_schedule = enum_value<AlphaSchedule>(t, "learning.alpha_schedule");
  l->alpha_power = num(t, "learning.alpha_power");
  l->update = enum_value<UpdateRule>(t, "learning.update");
  l->lm_lambda0 = num(t, "learning.lm_lambda0");
  l->lm_lambda_decay = num(t, "learning.lm_lambda_decay");
  l->n_min = static_cast<int>(integer(t, "learning.n_min"));
  l->n_max = static_cast<int>(integer(t, "learning.n_max"));
  l->grad_rel_tol = num(t, "learning.grad_rel_tol");
  l->grad_abs_tol = num(t, "learning.grad_abs_tol");
  l->update_on_nmax = boolean(t, "learning.update_on_nmax");
  l->max_updates = static_cast<int>(integer(t, "learning.max_updates"));
  l->max_episodes = integer(t, "learning.max_episodes");
  l->theta_tol = num(t, "learning.theta_tol");
  l->patience = static_cast<int>(integer(t, "learning.patience"));
  l->theta_abs_max = num(t, "learning.theta_abs_max");
  l->sync = boolean(t, "learning.sync");
}

}  // namespace

CellOptions build_cell(const toml::table& t, ScenarioKind kind) {
  const ScenarioRegistration* scenario = find_scenario(kind);
  if (!scenario) throw ConfigError("scenario.kind", "scenario.kind: internal error, no registered scenario");
  const TomlValues values(t);
  CellOptions cell;
  cell.scenario = kind;
  learning_options(t, &cell.learning);
  cell.record_episodes = boolean(t, "record.episodes");
  try {
    scenario->build(values, &cell);
    for (const toml::node& node : *t["agents"].as_array()) {
      AgentOptions a;
      a.name = *(*node.as_table())["name"].value<std::string>();
      const std::string prefix = "agents." + a.name;
      a.sigma = num(t, prefix + ".sigma");
      a.sigma_min = num(t, prefix + ".sigma_min");
      a.sigma_decay = num(t, prefix + ".sigma_decay");
      scenario->build_agent(values, prefix, &a);  // policy and parameter layout
      cell.agents.push_back(std::move(a));
    }
  } catch (const OptionError& e) {
    throw ConfigError(e.violation.key, e.violation.message);
  }

  // The cross-field rules (n_min ≤ n_max, sigma_min ≤ sigma, start and reach inside the screen,
  // init within its box, the parameter limits) are the engine's: the same check run_study applies.
  if (std::optional<OptionViolation> v = find_violation(cell)) throw ConfigError(v->key, v->message);
  return cell;
}

}  // namespace hmco::config
