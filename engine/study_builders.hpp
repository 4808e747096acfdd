#pragma once
// Building studies in code, without TOML: agents with the parameter layout (names, units, boxes)
// the config layer gives them, and a one-cell study. Used by tests, benchmarks and embedding code.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/study.hpp"

namespace hmco {

// Names and units of an agent's learned parameters, from its family: "theta" (rotation), "w0".."wH−1"
// (rbf) [rad]; the learned gains "kp" [N m/rad], "kd" [N m s/rad] in `learns` order (gains). The one
// place that defines the `param_name` / `param_units` contract of the result file. The agents of a
// built-in scenario are built in its folder (engine/scenarios/<name>/<name>_builders.hpp).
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
