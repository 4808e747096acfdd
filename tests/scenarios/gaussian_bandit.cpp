#include "tests/scenarios/gaussian_bandit.hpp"

#include <limits>

#include "engine/rng.hpp"

namespace hmco::testing {

BanditScenario::BanditScenario(Lanes* lanes) : lanes_(*lanes), optimum_(Eigen::ArrayXd::Zero(lanes->count)) {}

void BanditScenario::start_run(int lane) {
  optimum_[lane] = lanes_.cell[lane]->registered.get<BanditOptions>()->optimum;
}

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
    lanes_.done[lane] = 0;
    agent.score(lane, 0) += eps / sd;  // (a − θ)/Σ with a − θ = √Σ·ε
  }
}

namespace {

std::optional<OptionViolation> out_of_range(const std::string& key, double value, const Interval& range) {
  if (range.contains(value)) return std::nullopt;
  return OptionViolation{key, key + " = " + float_literal(value) + " is out of range: allowed " + interval_text(range)};
}

std::optional<OptionViolation> check(const CellOptions& c) {
  const BanditOptions* o = c.registered.get<BanditOptions>();
  if (!o) return OptionViolation{"scenario", "scenario: a bandit cell needs BanditOptions in CellOptions::registered"};
  if (auto v = out_of_range("scenario.optimum", o->optimum, kOptimumRange)) return v;
  if (c.agents.size() != 1)
    return OptionViolation{"agents", "agents: a bandit study has " + std::to_string(c.agents.size()) +
                                         " agents: allowed exactly one"};
  const AgentOptions& a = c.agents[0];
  if (a.init.size() != 1) return OptionViolation{"agents." + a.name + ".init", "agents." + a.name + ".init: one action"};
  return out_of_range("agents." + a.name + ".init.action", a.init[0], kInitRange);
}

void build(const ConfigValues& t, CellOptions* cell) {
  cell->registered = AnyOptions(BanditOptions{t.number("scenario.optimum")});
}

void build_agent(const ConfigValues& t, const std::string& prefix, AgentOptions* a) {
  a->init = {t.number(prefix + ".init.action")};
  a->lower = {-std::numeric_limits<double>::infinity()};
  a->upper = {std::numeric_limits<double>::infinity()};
  a->param_names = {"action"};
  a->param_units = {"m"};
}

}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
ScenarioRegistration bandit_registration() {
  ScenarioRegistration r;
  r.name = "bandit";
  r.reference = "tests/scenarios/gaussian_bandit.hpp";
  r.make = [](Lanes* lanes) -> std::unique_ptr<Scenario> { return std::make_unique<BanditScenario>(lanes); };
  r.check = &check;
  r.build = &build;
  r.build_agent = &build_agent;
  r.defaults = {{"scenario.horizon", "1"}, {"learning.gamma", "0.0"}};  // one step, its reward is the return
  r.keys = {
      {.path = "scenario.optimum", .lo = kOptimumRange.lo, .hi = kOptimumRange.hi, .def = "0.0",
       .doc = "c, the best action: r = −(a − c)²"},
      {.path = "agents.*.init.action", .lo = kInitRange.lo, .hi = kInitRange.hi, .def = "0.0",
       .doc = "initial θ, the mean action"},
  };
  return r;
}
#pragma GCC diagnostic pop

const ScenarioKind kBandit = register_scenario(&bandit_registration);

}  // namespace hmco::testing
