#pragma once
// A third scenario that lives only under tests/: it proves that a scenario is its files plus one
// registration (engine/scenarios/registry.hpp), with no edit to the engine or the config layer.
// Linked into a program it registers in bandit_linked.cpp; built as a plugin
// (engine/scenarios/plugin.hpp) its registration is bandit_plugin.cpp's.
//
// A one-step Gaussian bandit: the agent plays a ~ N(θ, Σ) and earns r = −(a − c)², so the expected
// return −((θ − c)² + Σ) is highest at the known optimum θ* = c (`scenario.optimum`), for any Σ.
// The score of a step is ∂ log π/∂θ = (a − θ)/Σ.
#include "engine/scenarios/registry.hpp"

namespace hmco::testing {

// Its options, described field by field in gaussian_bandit.cpp (keys, ranges, units, meanings).
struct BanditOptions {
  double optimum = 0.0;             // c, the best action [m]

  bool operator==(const BanditOptions&) const = default;
};

// The agent's one parameter as the study file states it.
struct BanditAgentParams {
  double action = 0.0;              // initial θ, the mean action [m]

  bool operator==(const BanditAgentParams&) const = default;
};

// Its per-lane state (engine/scenarios/lane_state.hpp), built from the study's first cell.
class BanditState {
 public:
  explicit BanditState(const CellOptions&) {}
  LaneState table;

 protected:
  LaneArray<double> optimum_{table, "optimum"};  // c of the lane's cell
};

class BanditScenario final : public Scenario, public BanditState {
 public:
  explicit BanditScenario(Lanes* lanes);
  void start_run(int lane) override;
  void start_episode(int) override {}
  void policy_changed(int) override {}
  void step(int begin, int end) override;
  double output_state(int output, int lane) const override;  // optimum_final: the optimum c
  const LaneState* lane_state() const override { return &table; }

 private:
  Lanes& lanes_;
};

ScenarioRegistration bandit_registration();
extern const ScenarioKind kBandit;  // registered in bandit_linked.cpp

}  // namespace hmco::testing
