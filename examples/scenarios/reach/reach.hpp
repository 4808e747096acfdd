#pragma once
// A one-joint reach under shared control (README.md beside this file has the model and its
// equations): a human with stiffness, damping and a reaction delay pulls the joint towards a
// target; a machine adds a torque with assistance gains it learns. Its Gaussian policy is over the
// gains: each episode it plays k̃ = θ + √Σ·ε (ε ~ N(0, I)) and holds them for the episode, so the
// score of the episode is ∂ log π/∂θ = (k̃ − θ)/Σ = ε/√Σ.
//
// A scenario plugin: built against an installed hmco (CMakeLists.txt), loaded by hmco --plugin.
#include "engine/scenarios/plugin.hpp"

namespace reach {

// The options of one cell: the `scenario.*` keys, each described in reach_registration.cpp (key,
// unit, range, meaning); the initialisers are the defaults.
struct ReachOptions {
  double inertia = 0.2;             // I [kg m²]
  double friction = 0.05;           // c [N m s/rad], viscous
  double human_stiffness = 2.0;     // k_h [N m/rad]
  double human_damping = 0.3;       // b_h [N m s/rad]
  double human_delay = 0.1;         // d [s], the human's reaction delay
  double human_noise = 0.0;         // a [N m]: the human's torque noise is U(−a, a) per step
  double target = 0.5;              // q* [rad], the mean target (the joint starts at 0 at rest)
  double target_spread = 0.0;       // s [rad]: each episode's target is q* + U(−s, s)
  double effort = 0.1;              // ρ [rad²/(N m)²], weight of the machine's torque in the cost

  bool operator==(const ReachOptions&) const = default;
};

// The machine's two gains as the study file states them (agents.*.init.*); build_agent turns them
// into its learned parameters.
struct MachineGains {
  double stiffness = 0.0;           // initial k_m [N m/rad]
  double damping = 0.0;             // initial b_m [N m s/rad]

  bool operator==(const MachineGains&) const = default;
};

// The human sees the joint as it was round(d / Δt) steps ago; each lane keeps that many past states.
inline constexpr int kMaxDelaySteps = 60;
inline constexpr int kHistory = kMaxDelaySteps + 1;

// Its per-lane state, declared once (engine/scenarios/lane_state.hpp): each array with its name,
// elements per lane and initial value. ReachScenario allocates it; memory() counts it, built from
// the study's first cell as the scenario builds it (lane_state_memory).
class ReachState {
 public:
  explicit ReachState(const hmco::CellOptions&) {}
  hmco::LaneState table;  // before the arrays: they enter it in declaration order

  // Public as the built-ins' state is (tests read it).
  hmco::LaneArray<double> angle{table, "angle"}, rate{table, "rate"};  // q [rad], ω [rad/s]
  hmco::LaneArray<double> goal{table, "goal"};                         // this episode's target [rad]
  hmco::LaneArray<double> stiffness{table, "stiffness"}, damping{table, "damping"};  // the machine's gains of this episode, k̃ (k_m, b_m)
  // Cell constants; inertia 1: a lane without a run stays finite when stepped.
  hmco::LaneArray<double> inertia{table, "inertia", 1, 1.0}, friction{table, "friction"},
      human_stiffness{table, "human_stiffness"}, human_damping{table, "human_damping"},
      human_noise{table, "human_noise"}, effort{table, "effort"}, dt{table, "dt"};
  hmco::LaneArray<int> delay_steps{table, "delay_steps"};  // n_d = round(d / Δt)
  // (lanes × kHistory): the state after step j at slot j mod kHistory.
  hmco::LaneArray<double> history_angle{table, "history_angle", kHistory}, history_rate{table, "history_rate", kHistory};
};

class ReachScenario final : public hmco::Scenario, public ReachState {
 public:
  explicit ReachScenario(hmco::Lanes* lanes);
  void start_run(int lane) override;
  void start_episode(int lane) override;
  void policy_changed(int) override {}  // the gains are drawn at each episode's start
  void step(int begin, int end) override;
  const hmco::LaneState* lane_state() const override { return &table; }

 private:
  void begin_episode(int lane, hmco::DrawPurpose purpose);
  hmco::Lanes& lanes_;
};

// The registration (reach_registration.cpp): keys, builders, rules and memory.
hmco::ScenarioRegistration reach_registration();

}  // namespace reach
