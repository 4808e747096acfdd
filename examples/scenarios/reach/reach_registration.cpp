// The reach scenario's registration (engine/scenarios/registry.hpp): its name, its keys with their
// defaults, ranges and meanings, the builders from the study file, the rules a cell must keep and
// the memory it allocates — and, last, the one line that makes this library a plugin.
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "reach.hpp"

namespace reach {
namespace {

using hmco::AgentOptions;
using hmco::CellOptions;
using hmco::ConfigValues;
using hmco::OptionViolation;

std::optional<OptionViolation> out_of_range(const std::string& key, double value, const Interval& range) {
  if (range.contains(value)) return std::nullopt;
  return OptionViolation{key, key + " = " + hmco::float_literal(value) + " is out of range: allowed " +
                                  hmco::interval_text(range)};
}

// The rules of a cell, for study files and for studies built in code (hmco::is_valid calls it).
std::optional<OptionViolation> check(const CellOptions& c) {
  const ReachOptions* o = c.registered.get<ReachOptions>();
  if (!o) return OptionViolation{"scenario", "scenario: a reach cell needs ReachOptions in CellOptions::registered"};
  for (const auto& [key, value, range] : {std::tuple{"scenario.joint_inertia", o->inertia, kInertiaRange},
                                          std::tuple{"scenario.joint_friction", o->friction, kGainRange},
                                          std::tuple{"scenario.human_stiffness", o->human_stiffness, kGainRange},
                                          std::tuple{"scenario.human_damping", o->human_damping, kGainRange},
                                          std::tuple{"scenario.human_delay", o->human_delay, kDelayRange},
                                          std::tuple{"scenario.human_torque_noise", o->human_noise, kNoiseRange},
                                          std::tuple{"scenario.target", o->target, kTargetRange},
                                          std::tuple{"scenario.target_spread", o->target_spread, kSpreadRange},
                                          std::tuple{"scenario.effort", o->effort, kEffortRange}})
    if (auto v = out_of_range(key, value, range)) return v;
  if (std::lround(o->human_delay / c.learning.dt) > kMaxDelaySteps)
    return OptionViolation{"scenario.human_delay", "scenario.human_delay = " + hmco::float_literal(o->human_delay) +
                                                       " s is more than " + std::to_string(kMaxDelaySteps) +
                                                       " steps of learning.dt: allowed at most " +
                                                       std::to_string(kMaxDelaySteps) + " · dt"};
  if (c.agents.size() != 1)
    return OptionViolation{"agents", "agents: a reach study has " + std::to_string(c.agents.size()) +
                                         " agents: allowed exactly one (the machine)"};
  const AgentOptions& a = c.agents[0];
  if (a.init.size() != 2)
    return OptionViolation{"agents." + a.name + ".init", "agents." + a.name + ".init: two gains (stiffness, damping)"};
  if (auto v = out_of_range("agents." + a.name + ".init.stiffness", a.init[0], kInitRange)) return v;
  return out_of_range("agents." + a.name + ".init.damping", a.init[1], kInitRange);
}

void build(const ConfigValues& t, CellOptions* cell) {
  ReachOptions o;
  o.inertia = t.number("scenario.joint_inertia");
  o.friction = t.number("scenario.joint_friction");
  o.human_stiffness = t.number("scenario.human_stiffness");
  o.human_damping = t.number("scenario.human_damping");
  o.human_delay = t.number("scenario.human_delay");
  o.human_noise = t.number("scenario.human_torque_noise");
  o.target = t.number("scenario.target");
  o.target_spread = t.number("scenario.target_spread");
  o.effort = t.number("scenario.effort");
  cell->registered = hmco::AnyOptions(o);
}

// The machine learns two gains; their names and units are the result file's param_name / param_units.
void build_agent(const ConfigValues& t, const std::string& prefix, AgentOptions* a) {
  a->init = {t.number(prefix + ".init.stiffness"), t.number(prefix + ".init.damping")};
  a->lower.assign(2, -std::numeric_limits<double>::infinity());
  a->upper.assign(2, std::numeric_limits<double>::infinity());
  a->param_names = {"stiffness", "damping"};
  a->param_units = {"N m/rad", "N m s/rad"};
}

// Everything ReachScenario's constructor allocates (hmco plan's memory bound).
hmco::ScenarioMemory memory(const CellOptions&) {
  hmco::ScenarioMemory m;
  m.lane_arrays.assign(ReachScenario::kLaneDoubles, sizeof(double));
  m.lane_arrays.push_back(sizeof(int));                       // delay_steps
  m.lane_arrays.push_back(kHistory * sizeof(double));         // history_angle
  m.lane_arrays.push_back(kHistory * sizeof(double));         // history_rate
  m.block_bytes = sizeof(ReachScenario);
  return m;
}

}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
hmco::ScenarioRegistration reach_registration() {
  hmco::ScenarioRegistration r;
  r.name = "reach";
  r.reference = "examples/scenarios/reach/README.md";
  r.make = [](hmco::Lanes* lanes) -> std::unique_ptr<hmco::Scenario> { return std::make_unique<ReachScenario>(lanes); };
  r.check = &check;
  r.build = &build;
  r.build_agent = &build_agent;
  r.memory = &memory;
  r.defaults = {{"scenario.horizon", "90"}, {"learning.gamma", "0.98"}, {"agents.*.sigma", "0.01"}};
  const auto row = [](std::string_view path, const Interval& range, std::string_view def, std::string_view doc) {
    return hmco::KeySpec{.path = path, .lo = range.lo, .hi = range.hi, .lo_open = range.lo_open,
                         .hi_open = range.hi_open, .def = def, .doc = doc};
  };
  r.keys = {
      row("scenario.joint_inertia", kInertiaRange, "0.2", "I, the joint's inertia [kg m²]"),
      row("scenario.joint_friction", kGainRange, "0.05", "c, viscous friction of the joint [N m s/rad]"),
      row("scenario.human_stiffness", kGainRange, "2.0", "k_h, the human's stiffness towards the target [N m/rad]"),
      row("scenario.human_damping", kGainRange, "0.3", "b_h, the human's damping [N m s/rad]"),
      row("scenario.human_delay", kDelayRange, "0.1",
          "d, the human's reaction delay [s]: it acts on the joint as it was round(d/dt) steps ago (≤ 60)"),
      row("scenario.human_torque_noise", kNoiseRange, "0.0", "a, the human's torque noise U(−a, a) per step [N m]"),
      row("scenario.target", kTargetRange, "0.5", "q*, the target angle [rad]; every episode starts at 0 at rest"),
      row("scenario.target_spread", kSpreadRange, "0.0", "s: each episode's target is q* + U(−s, s) [rad]"),
      row("scenario.effort", kEffortRange, "0.1",
          "ρ, weight of the machine's torque: r = −((q* − q)² + ρ τ_m²) Δt [rad²/(N m)²]"),
      row("agents.*.init.stiffness", kInitRange, "0.0", "initial θ_0, the machine's assistance stiffness k_m [N m/rad]"),
      row("agents.*.init.damping", kInitRange, "0.0", "initial θ_1, the machine's assistance damping b_m [N m s/rad]"),
  };
  return r;
}
#pragma GCC diagnostic pop

}  // namespace reach

HMCO_PLUGIN(reach::reach_registration);
