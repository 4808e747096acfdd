#pragma once
// Studies built in code, so engine tests do not depend on the TOML layer.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "engine/scenarios/joystick/joystick_builders.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/scenarios/seesaw/seesaw_builders.hpp"
#include "engine/study_builders.hpp"

namespace hmco::testing {

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

// One joystick agent ("machine") with the rotation family (rbf_grid = 0) or an n×n RBF field.
inline AgentOptions joystick_agent(double theta0_rad, double sigma, int rbf_grid = 0) {
  return hmco::joystick_agent("machine", theta0_rad, sigma, rbf_grid);
}

// The thesis' joystick (engine/MODEL.md §8): screen 70, γ = 0.85, Σ = 0.1, α₀ = 0.9 harmonic, LM update.
inline CellOptions joystick_cell(double twist_deg, double theta0_deg = 0.0, int rbf_grid = 0) {
  CellOptions c;
  c.scenario = ScenarioKind::kJoystick;
  joystick_options(c).twist_rad = deg(twist_deg);
  joystick_options(c).twist_end_rad = deg(twist_deg);
  c.agents.push_back(joystick_agent(deg(theta0_deg), 0.1, rbf_grid));
  return c;
}

inline Study single_cell_study(const CellOptions& cell, int replicates, std::uint64_t seed = 1) {
  return hmco::single_cell_study(cell, replicates, seed, "test");
}

}  // namespace hmco::testing

namespace hmco::testing {

// A seesaw agent learning the gains in `learns` (0 = kp, 1 = kd) from `init`, the others fixed.
inline AgentOptions seesaw_agent(const std::string& name, std::vector<int> learns, double sigma,
                                 double kp0 = 0.0, double kd0 = 1.0, Exploration exploration = Exploration::kAction) {
  return hmco::seesaw_agent(name, learns, sigma, kp0, kd0, exploration);
}

// The thesis' seesaw (engine/MODEL.md §8): J = 1, k_ph = 10, k_dh = 0, γ = 0.95, K = 120, one agent on kd.
inline CellOptions seesaw_cell(double kd0 = 1.0, double sigma = 1.0) {
  CellOptions c;
  c.scenario = ScenarioKind::kSeesaw;
  c.learning.horizon = 120;
  c.learning.gamma = 0.95;
  c.agents.push_back(seesaw_agent("machine", {1}, sigma, 0.0, kd0));
  return c;
}

}  // namespace hmco::testing
