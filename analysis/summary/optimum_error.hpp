#pragma once
// The error of each kept run against a cell's analytic optimum (summarize.hpp's definitions):
// the joystick's twist β, or the seesaw's critical damping k_d* (fixed, or per run on the manifold).
#include <cstdint>
#include <utility>
#include <vector>

#include "analysis/summary/cell_config.hpp"
#include "analysis/summary/run_params.hpp"
#include "analysis/summary/summarize.hpp"

namespace hmco::summary {

struct OptimumError {
  Optimum optimum = Optimum::kNone;
  double value = 0;                 // β [deg] or k_d*; NaN when none or per run (manifold)
  double tolerance = 0;             // the "within" band: degrees, or the relative gain band; NaN if none
  std::vector<double> errors;       // one per judged run: wrapped error [deg] or k_d − k_d*
  std::int64_t hits = 0, judged = 0;  // runs within the band, runs judged
  std::int64_t winding_zero = 0, winding_plus_one = 0, winding_minus_one = 0, winding_other = 0;
};

// No optimum known: NaN value and band, nothing judged.
OptimumError no_optimum();

// Winding number and wrapped error of d = θ − β [deg]: k = ⌈(d − 180)/360⌉, wrap = d − 360 k ∈ (−180, 180].
std::pair<std::int64_t, double> wind(double d_deg);

// The joystick's task change of a cell (engine/MODEL.md §6.5): β shifts by delta_deg from update
// `update` on, over `span` updates. A run is judged against the β in force after its last update.
struct TwistChange {
  double delta_deg = 0.0;
  long long update = 1, span = 1;
  double beta_after(double beta_deg, long long updates) const;  // β [deg] after `updates` updates
};

// Joystick with a uniform twist β [deg] (shifted per run by `change`): per run the angle parameter
// with the largest |wrap| of θ + x − β, x the adapting human's final compensation (0 for a fixed
// human). `value` is β after the whole change.
OptimumError twist_error(const results::ResultFile& f, const std::vector<ParamInfo>& info,
                         const std::vector<std::int64_t>& kept, double beta_deg, double tolerance_deg,
                         const TwistChange& change = {});

// Seesaw whose agents learn k_d: the distance to critical damping, k_d* from the cell's config
// (K_p fixed) or per run (some agent learns k_p: the critical manifold).
OptimumError critical_damping_error(const results::ResultFile& f, const std::vector<ParamInfo>& info,
                                    const std::vector<std::int64_t>& kept, const CellConfig& config,
                                    std::int32_t cell, double tolerance_rel);

}  // namespace hmco::summary
