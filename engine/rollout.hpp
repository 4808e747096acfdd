#pragma once
// A deterministic rollout of one cell (`hmco simulate`, ScenarioRegistration::rollout): named
// columns of equal length, the first the time axis. analysis/results/rollout_file.hpp writes it as
// CSV or HDF5 (analysis/results/FORMAT.md §10).
#include <string>
#include <vector>

namespace hmco {

struct RolloutColumn {
  std::string name;                 // HDF5 dataset
  std::string csv_name;             // CSV header, with the unit
  std::string units;                // HDF5 `units` attribute
  std::vector<double> values;
};
using Rollout = std::vector<RolloutColumn>;  // the first column is the time axis

}  // namespace hmco
