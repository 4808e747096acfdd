#pragma once
// Building studies in code, without TOML: agents with the parameter layout (names, units, boxes)
// the config layer gives them, and a one-cell study. Used by tests, benchmarks and embedding code.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "engine/study.hpp"

namespace hmco {

// A joystick agent: the rotation family (rbf_grid = 0, H = 1) or an n×n RBF field (H = n²), every
// parameter at theta0 [rad], no box.
inline AgentOptions joystick_agent(const std::string& name, double theta0, double sigma, int rbf_grid = 0) {
  AgentOptions a;
  a.name = name;
  a.sigma = sigma;
  a.sigma_min = std::min(1e-3, sigma);
  const int h = rbf_grid > 0 ? rbf_grid * rbf_grid : 1;
  a.policy = rbf_grid > 0 ? PolicyFamily::kRbf : PolicyFamily::kRotation;
  a.rbf_grid = rbf_grid > 0 ? rbf_grid : 1;
  a.init.assign(h, theta0);
  a.lower.assign(h, -std::numeric_limits<double>::infinity());
  a.upper.assign(h, std::numeric_limits<double>::infinity());
  for (int i = 0; i < h; ++i) {
    // (Appended rather than `"w" + to_string(i)`, which trips a GCC 12 -Wrestrict false positive.)
    std::string name = rbf_grid > 0 ? "w" : "theta";
    if (rbf_grid > 0) name += std::to_string(i);
    a.param_names.push_back(name);
    a.param_units.push_back("rad");
  }
  return a;
}

// A seesaw agent learning the gains in `learns` (0 = kp, 1 = kd, ascending) from kp0 / kd0; the
// gains it does not learn stay at those values. No box.
inline AgentOptions seesaw_agent(const std::string& name, std::vector<int> learns, double sigma, double kp0,
                                 double kd0, Exploration exploration = Exploration::kAction) {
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

// One cell, `replicates` runs, independent streams.
inline Study single_cell_study(const CellOptions& cell, int replicates, std::uint64_t seed = 1,
                               const std::string& name = "study") {
  Study s;
  s.name = name;
  s.seed = seed;
  s.replicates = replicates;
  s.cells.push_back(cell);
  s.cell_index.push_back({});
  return s;
}

}  // namespace hmco
