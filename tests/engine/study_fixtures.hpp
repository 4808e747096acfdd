#pragma once
// Studies built in code, so engine tests do not depend on the TOML layer.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "engine/study.hpp"

namespace hmco::testing {

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

// One joystick agent ("machine") with the rotation family (rbf_grid = 0) or an n×n RBF field.
inline AgentOptions joystick_agent(double theta0_rad, double sigma, int rbf_grid = 0) {
  AgentOptions a;
  a.name = "machine";
  a.sigma = sigma;
  a.sigma_min = std::min(1e-3, sigma);
  const int h = rbf_grid > 0 ? rbf_grid * rbf_grid : 1;
  a.policy = rbf_grid > 0 ? PolicyFamily::kRbf : PolicyFamily::kRotation;
  a.rbf_grid = rbf_grid > 0 ? rbf_grid : 1;
  a.init.assign(h, theta0_rad);
  a.lower.assign(h, -std::numeric_limits<double>::infinity());
  a.upper.assign(h, std::numeric_limits<double>::infinity());
  for (int i = 0; i < h; ++i) {
    a.param_names.push_back(rbf_grid > 0 ? "w" + std::to_string(i) : "theta");
    a.param_units.push_back("rad");
  }
  return a;
}

// The thesis' joystick (SPEC §8): screen 70, γ = 0.85, Σ = 0.1, α₀ = 0.9 harmonic, LM update.
inline CellOptions joystick_cell(double twist_deg, double theta0_deg = 0.0, int rbf_grid = 0) {
  CellOptions c;
  c.scenario = ScenarioKind::kJoystick;
  c.joystick.twist_rad = deg(twist_deg);
  c.joystick.twist_end_rad = deg(twist_deg);
  c.agents.push_back(joystick_agent(deg(theta0_deg), 0.1, rbf_grid));
  return c;
}

inline Study single_cell_study(const CellOptions& cell, int replicates, std::uint64_t seed = 1) {
  Study s;
  s.name = "test";
  s.seed = seed;
  s.replicates = replicates;
  s.cells.push_back(cell);
  s.cell_index.push_back({});
  return s;
}

}  // namespace hmco::testing

namespace hmco::testing {

// A seesaw agent learning the gains in `learns` (0 = kp, 1 = kd) from `init`, the others fixed.
inline AgentOptions seesaw_agent(const std::string& name, std::vector<int> learns, double sigma,
                                 double kp0 = 0.0, double kd0 = 1.0, Exploration exploration = Exploration::kAction) {
  AgentOptions a;
  a.name = name;
  a.policy = PolicyFamily::kGains;
  a.exploration = exploration;
  a.sigma = sigma;
  a.sigma_min = std::min(1e-3, sigma);
  a.learns = learns;
  a.fixed_kp = kp0;
  a.fixed_kd = kd0;
  for (int g : learns) {
    a.init.push_back(g == 0 ? kp0 : kd0);
    a.lower.push_back(-std::numeric_limits<double>::infinity());
    a.upper.push_back(std::numeric_limits<double>::infinity());
    a.param_names.push_back(g == 0 ? "kp" : "kd");
    a.param_units.push_back(g == 0 ? "N m/rad" : "N m s/rad");
  }
  return a;
}

// The thesis' seesaw (SPEC §8): J = 1, k_ph = 10, k_dh = 0, γ = 0.95, K = 120, one agent on kd.
inline CellOptions seesaw_cell(double kd0 = 1.0, double sigma = 1.0) {
  CellOptions c;
  c.scenario = ScenarioKind::kSeesaw;
  c.learning.horizon = 120;
  c.learning.gamma = 0.95;
  c.agents.push_back(seesaw_agent("machine", {1}, sigma, 0.0, kd0));
  return c;
}

}  // namespace hmco::testing
