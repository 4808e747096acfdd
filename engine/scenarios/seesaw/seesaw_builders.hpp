#pragma once
// Building a seesaw agent in code, without TOML (tests, benchmarks, embedding code): the parameter layout
// (names, units, boxes) the config layer gives it (engine/study_builders.hpp).
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "engine/study_builders.hpp"

namespace hmco {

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

}  // namespace hmco
