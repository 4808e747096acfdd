#include "engine/option_groups.hpp"

#include "engine/scenarios/registry.hpp"

namespace hmco {

std::span<const OptionsGroup> shared_options() {
  static const std::vector<OptionsGroup> groups = {
      cell_group(cell_fields()),
      member_group<&CellOptions::learning>(learning_fields()),
      agent_group(agent_fields()),
  };
  return groups;
}

std::vector<const OptionsGroup*> options_of(ScenarioKind kind) {
  std::vector<const OptionsGroup*> out;
  for (const OptionsGroup& g : shared_options()) out.push_back(&g);
  if (const ScenarioRegistration* r = find_scenario(kind))
    for (const OptionsGroup& g : r->options) out.push_back(&g);
  return out;
}

namespace {

struct Located {
  const OptionsGroup* group = nullptr;
  const Field* field = nullptr;
};

Located locate(ScenarioKind kind, std::string_view key) {
  for (const OptionsGroup* g : options_of(kind))
    for (const Field& f : g->fields)
      if (f.key == key) return {g, &f};
  return {};
}

}  // namespace

const Field* find_field(ScenarioKind kind, std::string_view key) { return locate(kind, key).field; }

CellOptions default_cell(ScenarioKind kind) {
  CellOptions cell;
  cell.scenario = kind;
  AgentOptions agent;
  if (const ScenarioRegistration* r = find_scenario(kind); r && r->defaults) r->defaults(&cell, &agent);
  return cell;
}

AgentOptions default_agent(ScenarioKind kind) {
  CellOptions cell;
  cell.scenario = kind;
  AgentOptions agent;
  if (const ScenarioRegistration* r = find_scenario(kind); r && r->defaults) r->defaults(&cell, &agent);
  return agent;
}

std::optional<FieldValue> get_option(const CellOptions& cell, std::string_view key, std::size_t agent) {
  const Located at = locate(cell.scenario, key);
  if (!at.field || (at.group->per_agent && agent >= cell.agents.size())) return std::nullopt;
  static const AgentOptions kNoAgent;
  return at.field->get(at.group->in(cell, at.group->per_agent ? cell.agents[agent] : kNoAgent));
}

bool set_option(CellOptions* cell, std::string_view key, const FieldValue& value, std::size_t agent) {
  const Located at = locate(cell->scenario, key);
  if (!at.field || (at.group->per_agent && agent >= cell->agents.size())) return false;
  AgentOptions unused;
  return at.group->set(*cell, at.group->per_agent ? cell->agents[agent] : unused, *at.field, value);
}

}  // namespace hmco
