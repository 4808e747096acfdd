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
