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

// Names and units of an agent's learned parameters, from its family: "theta" (rotation), "w0".."wH−1"
// (rbf) [rad]; the learned gains "kp" [N m/rad], "kd" [N m s/rad] in `learns` order (seesaw). The one
// place that defines the `param_name` / `param_units` contract of the result file.
inline void describe_parameters(AgentOptions* a) {
  a->param_names.clear();
  a->param_units.clear();
  if (a->policy == PolicyFamily::kGains) {
    for (int g : a->learns) {
      a->param_names.push_back(g == 0 ? "kp" : "kd");
      a->param_units.push_back(g == 0 ? "N m/rad" : "N m s/rad");
    }
    return;
  }
  if (a->policy == PolicyFamily::kRotation) {
    a->param_names.push_back("theta");
    a->param_units.push_back("rad");
    return;
  }
  for (int i = 0; i < a->rbf_grid * a->rbf_grid; ++i) {
    std::string name = "w";  // appended, not "w" + …: GCC 12 raises a false -Wrestrict on the latter
    name += std::to_string(i);
    a->param_names.push_back(name);
    a->param_units.push_back("rad");
  }
}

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
  describe_parameters(&a);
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
  }
  describe_parameters(&a);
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
