// The reach scenario's registration (engine/scenarios/registry.hpp): its name, its options
// described field by field (key, unit, range, meaning; the structs' initialisers are the defaults),
// the builders from the study file, the rules a cell must keep beyond the ranges, the memory it
// allocates — and, last, the one line that makes this library a plugin.
#include <cmath>
#include <limits>
#include <string>

#include "reach.hpp"

namespace reach {
namespace {

using hmco::AgentOptions;
using hmco::CellOptions;
using hmco::ConfigValues;
using hmco::OptionViolation;
using hmco::closed;
using hmco::field;
using hmco::open_lo;

// GCC 12 warns about designated initializers that leave defaulted members out; leaving them out is
// the point of the defaults.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

const hmco::FieldList<ReachOptions>& reach_fields() {
  using R = ReachOptions;
  static const hmco::FieldList<R> fields = {
      field<&R::inertia>({.key = "scenario.joint_inertia", .unit = "kg m²", .range = open_lo(0, 1e3),
                          .meaning = "I, the joint's inertia"}),
      field<&R::friction>({.key = "scenario.joint_friction", .unit = "N m s/rad", .range = closed(0, 1e4),
                           .meaning = "c, viscous friction of the joint"}),
      field<&R::human_stiffness>({.key = "scenario.human_stiffness", .unit = "N m/rad", .range = closed(0, 1e4),
                                  .meaning = "k_h, the human's stiffness towards the target"}),
      field<&R::human_damping>({.key = "scenario.human_damping", .unit = "N m s/rad", .range = closed(0, 1e4),
                                .meaning = "b_h, the human's damping"}),
      field<&R::human_delay>({.key = "scenario.human_delay", .unit = "s", .range = closed(0, 1),
                              .range_doc = "[0, 1], at most 60 steps of scenario.dt",
                              .meaning = "d, the human's reaction delay: it acts on the joint as it was round(d/dt) steps ago"}),
      field<&R::human_noise>({.key = "scenario.human_torque_noise", .unit = "N m", .range = closed(0, 1e3),
                              .meaning = "a, the human's torque noise U(−a, a) per step"}),
      field<&R::target>({.key = "scenario.target", .unit = "rad", .range = closed(-3.14159, 3.14159),
                         .meaning = "q*, the target angle; every episode starts at 0 at rest"}),
      field<&R::target_spread>({.key = "scenario.target_spread", .unit = "rad", .range = closed(0, 3.14159),
                                .meaning = "s: each episode's target is q* + U(−s, s)"}),
      field<&R::effort>({.key = "scenario.effort", .unit = "rad²/(N m)²", .range = closed(0, 1e6),
                         .meaning = "ρ, weight of the machine's torque: r = −((q* − q)² + ρ τ_m²) Δt"}),
  };
  return fields;
}

const hmco::FieldList<MachineGains>& gain_fields() {
  using G = MachineGains;
  static const hmco::FieldList<G> fields = {
      field<&G::stiffness>({.key = "agents.*.init.stiffness", .unit = "N m/rad", .range = closed(-1e4, 1e4),
                            .meaning = "initial θ_0, the machine's assistance stiffness k_m"}),
      field<&G::damping>({.key = "agents.*.init.damping", .unit = "N m s/rad", .range = closed(-1e4, 1e4),
                          .meaning = "initial θ_1, the machine's assistance damping b_m"}),
  };
  return fields;
}

#pragma GCC diagnostic pop

// The rules of a cell beyond the fields' ranges (which hmco checks from the descriptions), for
// study files and for studies built in code (hmco::is_valid calls it).
std::optional<OptionViolation> check(const CellOptions& c) {
  const ReachOptions* o = c.registered.get<ReachOptions>();
  if (!o) return OptionViolation{"scenario", "scenario: a reach cell needs ReachOptions in CellOptions::registered"};
  if (std::lround(o->human_delay / c.learning.dt) > kMaxDelaySteps)
    return OptionViolation{"scenario.human_delay", "scenario.human_delay = " + hmco::float_literal(o->human_delay) +
                                                       " s is more than " + std::to_string(kMaxDelaySteps) +
                                                       " steps of scenario.dt: allowed at most " +
                                                       std::to_string(kMaxDelaySteps) + " · dt"};
  if (c.agents.size() != 1)
    return OptionViolation{"agents", "agents: a reach study has " + std::to_string(c.agents.size()) +
                                         " agents: allowed exactly one (the machine)"};
  const AgentOptions& a = c.agents[0];
  if (a.init.size() != 2)
    return OptionViolation{"agents." + a.name + ".init", "agents." + a.name + ".init: two gains (stiffness, damping)"};
  // The cell keeps the initial gains in AgentOptions::init: checked here against their fields' ranges.
  for (std::size_t h = 0; h < 2; ++h) {
    const hmco::Field& f = gain_fields().fields()[h];
    if (f.range.contains(a.init[h])) continue;
    const std::string key = "agents." + a.name + (h == 0 ? ".init.stiffness" : ".init.damping");
    return OptionViolation{key, key + " = " + hmco::float_literal(a.init[h]) + " is out of range: allowed " +
                                    hmco::interval_text(f.range)};
  }
  return std::nullopt;
}

void build(const ConfigValues& t, CellOptions* cell) {
  ReachOptions o;
  t.read(reach_fields(), &o);
  cell->registered.set(o);
}

// The machine learns two gains; their names and units are the result file's param_name / param_units.
void build_agent(const ConfigValues& t, const std::string& prefix, AgentOptions* a) {
  MachineGains g;
  t.read(gain_fields(), &g, prefix);
  a->init = {g.stiffness, g.damping};
  a->lower.assign(2, -std::numeric_limits<double>::infinity());
  a->upper.assign(2, std::numeric_limits<double>::infinity());
  a->param_names = {"stiffness", "damping"};
  a->param_units = {"N m/rad", "N m s/rad"};
}

// Its defaults of shared options: 1.5 s episodes, a long discount, gains explored by ±0.1.
void defaults(CellOptions* cell, AgentOptions* agent) {
  cell->learning.horizon = 90;
  cell->learning.gamma = 0.98;
  agent->sigma = 0.01;
}

}  // namespace

hmco::ScenarioRegistration reach_registration() {
  hmco::ScenarioRegistration r;
  r.name = "reach";
  r.reference = "examples/scenarios/reach/README.md";
  r.make = [](hmco::Lanes* lanes) -> std::unique_ptr<hmco::Scenario> { return std::make_unique<ReachScenario>(lanes); };
  r.check = &check;
  r.options = {hmco::registered_group(reach_fields()), hmco::layout_group(gain_fields())};
  r.defaults = &defaults;
  r.build = &build;
  r.build_agent = &build_agent;
  r.memory = &hmco::lane_state_memory<ReachState, ReachScenario>;  // its state's table (reach.hpp) and the object
  return r;
}

}  // namespace reach

HMCO_PLUGIN(reach::reach_registration);
