#pragma once
// Building a joystick agent in code, without TOML (tests, benchmarks, embedding code): the parameter layout
// (names, units, boxes) the config layer gives it (engine/study_builders.hpp).
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "engine/study_builders.hpp"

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
  describe_parameters(&a);
  return a;
}

}  // namespace hmco
