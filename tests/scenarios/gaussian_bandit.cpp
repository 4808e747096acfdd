#include "tests/scenarios/gaussian_bandit.hpp"

#include <limits>

#include "engine/rng.hpp"

namespace hmco::testing {

BanditScenario::BanditScenario(Lanes* lanes) : BanditState(*lanes->cell.at(0)), lanes_(*lanes) {
  table.allocate(lanes_.count);
}

void BanditScenario::start_run(int lane) {
  optimum_[lane] = lanes_.cell[lane]->registered.get<BanditOptions>()->optimum;
}

double BanditScenario::output_state(int /*output*/, int lane) const { return optimum_[lane]; }

void BanditScenario::step(int begin, int end) {
  AgentLanes& agent = lanes_.agents[0];
  for (int lane = begin; lane < end; ++lane) {
    const Philox4x32Block w =
        draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], DrawPurpose::kStep0);
    double eps, unused;
    box_muller(w[0], w[1], &eps, &unused);
    const double sd = agent.sigma_sqrt[lane];
    const double a = agent.theta(lane, 0) + sd * eps;
    lanes_.reward[lane] = -(a - optimum_[lane]) * (a - optimum_[lane]);
    lanes_.step_outputs[0][lane] = a;  // output mean_action: the loop mean of the actions
    lanes_.done[lane] = 0;
    agent.score(lane, 0) += eps / sd;  // (a − θ)/Σ with a − θ = √Σ·ε
  }
}

namespace {

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

const FieldList<BanditOptions>& bandit_fields() {
  static const FieldList<BanditOptions> fields = {
      field<&BanditOptions::optimum>({.key = "scenario.optimum", .unit = "m", .range = closed(-1e3, 1e3),
                                      .meaning = "c, the best action: r = −(a − c)²"}),
  };
  return fields;
}

const FieldList<BanditAgentParams>& param_fields() {
  static const FieldList<BanditAgentParams> fields = {
      field<&BanditAgentParams::action>({.key = "agents.*.init.action", .unit = "m", .range = closed(-1e3, 1e3),
                                         .meaning = "initial θ, the mean action"}),
  };
  return fields;
}

#pragma GCC diagnostic pop

// scenario.optimum's range is checked with the descriptions' rules; the agent's init, which the
// cell keeps in AgentOptions::init, is checked here against its field's range.
std::optional<OptionViolation> check(const CellOptions& c) {
  if (!c.registered.get<BanditOptions>())
    return OptionViolation{"scenario", "scenario: a bandit cell needs BanditOptions in CellOptions::registered"};
  if (c.agents.size() != 1)
    return OptionViolation{"agents", "agents: a bandit study has " + std::to_string(c.agents.size()) +
                                         " agents: allowed exactly one"};
  const AgentOptions& a = c.agents[0];
  if (a.init.size() != 1) return OptionViolation{"agents." + a.name + ".init", "agents." + a.name + ".init: one action"};
  const Interval& range = param_fields().find("agents.*.init.action")->range;
  if (range.contains(a.init[0])) return std::nullopt;
  const std::string key = "agents." + a.name + ".init.action";
  return OptionViolation{key, key + " = " + float_literal(a.init[0]) + " is out of range: allowed " + interval_text(range)};
}

void build(const ConfigValues& t, CellOptions* cell) {
  BanditOptions o;
  t.read(bandit_fields(), &o);
  cell->registered = AnyOptions(o);
}

void build_agent(const ConfigValues& t, const std::string& prefix, AgentOptions* a) {
  BanditAgentParams p;
  t.read(param_fields(), &p, prefix);
  a->init = {p.action};
  a->lower = {-std::numeric_limits<double>::infinity()};
  a->upper = {std::numeric_limits<double>::infinity()};
  a->param_names = {"action"};
  a->param_units = {"m"};
}

// One step, whose reward is the return.
void defaults(CellOptions* cell, AgentOptions*) {
  cell->learning.horizon = 1;
  cell->learning.gamma = 0.0;
}

}  // namespace

ScenarioRegistration bandit_registration() {
  ScenarioRegistration r;
  r.name = "bandit";
  r.reference = "tests/scenarios/gaussian_bandit.hpp";
  r.make = [](Lanes* lanes) -> std::unique_ptr<Scenario> { return std::make_unique<BanditScenario>(lanes); };
  r.check = &check;
  r.options = {registered_group(bandit_fields()), layout_group(param_fields())};
  r.defaults = &defaults;
  r.build = &build;
  r.build_agent = &build_agent;
  // Its per-run outputs (engine/scenarios/run_output.hpp), one of each shape: the mean action of
  // each update's loop (a per-step quantity the runner averages) and the optimum at the end.
  r.outputs = {
      {.name = "mean_action", .shape = OutputShape::kUpdate, .source = OutputSource::kStepMean, .slot = 0,
       .units = "m", .long_name = "mean action a over the loop's steps", .present = nullptr, .schema2_name = {}},
      {.name = "optimum_final", .shape = OutputShape::kRun, .source = OutputSource::kState, .slot = 0, .units = "m",
       .long_name = "the optimum c at the end of the run", .present = nullptr, .schema2_name = {}},
  };
  r.memory = &lane_state_memory<BanditState, BanditScenario>;
  return r;
}

}  // namespace hmco::testing
