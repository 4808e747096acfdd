#pragma once
// A one-joint reach under shared control (README.md beside this file has the model and its
// equations): a human with stiffness, damping and a reaction delay pulls the joint towards a
// target; a machine adds a torque with assistance gains it learns. Its Gaussian policy is over the
// gains: each episode it plays k̃ = θ + √Σ·ε (ε ~ N(0, I)) and holds them for the episode, so the
// score of the episode is ∂ log π/∂θ = (k̃ − θ)/Σ = ε/√Σ.
//
// A scenario plugin: built against an installed hmco (CMakeLists.txt), loaded by hmco --plugin.
#include <Eigen/Core>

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

class ReachScenario final : public hmco::Scenario {
 public:
  explicit ReachScenario(hmco::Lanes* lanes);
  void start_run(int lane) override;
  void start_episode(int lane) override;
  void policy_changed(int) override {}  // the gains are drawn at each episode's start
  void step(int begin, int end) override;

  // Per lane, public as the built-ins' state is (tests read it).
  Eigen::ArrayXd angle, rate;       // q [rad], ω [rad/s]
  Eigen::ArrayXd goal;              // this episode's target [rad]
  Eigen::ArrayXd stiffness, damping;  // the machine's gains of this episode, k̃ (k_m, b_m)
  Eigen::ArrayXd inertia, friction, human_stiffness, human_damping, human_noise, effort, dt;  // cell constants
  Eigen::ArrayXi delay_steps;       // n_d = round(d / Δt)
  Eigen::ArrayXd history_angle, history_rate;  // (lanes × kHistory): the state after step j at slot j mod kHistory

  // How many of the arrays above hold one double per lane (the constructor sizes them, memory()
  // counts them with delay_steps and the two histories).
  static constexpr int kLaneDoubles = 12;

 private:
  void begin_episode(int lane, hmco::DrawPurpose purpose);
  hmco::Lanes& lanes_;
};

// The registration (reach_registration.cpp): keys, builders, rules and memory.
hmco::ScenarioRegistration reach_registration();

}  // namespace reach
