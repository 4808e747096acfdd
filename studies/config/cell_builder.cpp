#include "studies/config/cell_builder.hpp"

#include "engine/scenarios/registry.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/toml_values.hpp"

namespace hmco::config {

CellOptions build_cell(const toml::table& t, ScenarioKind kind) {
  const ScenarioRegistration* scenario = find_scenario(kind);
  if (!scenario) throw ConfigError("scenario.kind", "scenario.kind: internal error, no registered scenario");
  const TomlValues values(t);
  CellOptions cell;
  values.read(cell_fields(), &cell);
  values.read(learning_fields(), &cell.learning);
  try {
    scenario->build(values, &cell);
    for (const toml::node& node : *t["agents"].as_array()) {
      AgentOptions a;
      const std::string prefix = "agents." + *(*node.as_table())["name"].value<std::string>();
      values.read(agent_fields(), &a, prefix);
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
