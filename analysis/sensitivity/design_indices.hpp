#pragma once
// Sensitivity indices of a design stored in a result file, from one value of a metric per cell.
// The layout is analysis/results/FORMAT.md's (designs): with P points per design, cell =
// sweep_cell · P + design_point, so a [sweep] crossed with the design gives one group of P cells per
// sweep cell, and each group gets its own indices.
// - saltelli: P = N (d + 2), the group's cells in point order are sobol_indices.hpp's y.
// - morris: P = N (d + 1), N trajectories; the factor a step moves is the one whose stored value
//   differs between the two points, its unit-cube change ±Δ (morris.hpp) signed as the stored
//   value's change (every range scale, linear or log, increases with the unit-cube coordinate).
// Other methods (sobol, lhs, random, grid) have neither A/B blocks nor trajectories: refused.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "analysis/results/result_reader.hpp"
#include "analysis/sensitivity/morris.hpp"
#include "analysis/sensitivity/sobol_indices.hpp"

namespace hmco::sensitivity {

// The file's design cannot give indices (none, another method, an inconsistent layout): a
// FormatError, so the commands exit 2 with the message.
class DesignError : public results::FormatError {
 public:
  using results::FormatError::FormatError;
};

// A design as a result file stores it (root attributes design_method, design_factors,
// design_samples, design_levels; per-cell design_point and one variable per factor).
struct Design {
  std::string method;
  std::vector<std::string> factors;         // variable names, factor order
  std::int64_t samples = 0;                 // N
  int levels = 0;                           // morris: grid levels p
  std::vector<std::int32_t> point;          // (cells) design_point
  std::vector<std::vector<double>> values;  // (factors × cells); morris needs them, saltelli not
};

struct GroupIndices {
  std::int64_t sweep_cell = 0;   // cells [sweep_cell · P, (sweep_cell + 1) · P)
  SobolResult sobol;             // method saltelli
  MorrisResult morris;           // method morris
};

// P, the design's points per sweep cell. Throws DesignError for a method without indices (naming
// saltelli and morris), unknown methods, no factors or N < 2.
std::int64_t design_points(const Design& design);

// One entry per sweep cell. `metric` has one value per cell (NaN: no value, see the estimators).
// Throws DesignError when the cells are not a whole number of groups, a cell's design_point is not
// cell mod P, or (morris) a step does not move exactly one factor; std::invalid_argument for bad
// options.
std::vector<GroupIndices> design_indices(std::span<const double> metric, const Design& design,
                                         const BootstrapOptions& options = {});

}  // namespace hmco::sensitivity
