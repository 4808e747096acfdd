#pragma once
// The error of each kept run against a cell's analytic optimum: what a scenario's summary
// (scenario_summary.hpp, in engine/scenarios/<name>/<name>_summary.cpp) computes, and the
// pieces it shares.
#include <cstdint>
#include <utility>
#include <vector>

#include "analysis/summary/summarize.hpp"

namespace hmco::summary {

struct OptimumError {
  Optimum optimum = Optimum::kNone;
  double value = 0;                 // the optimum (a twist β [deg], a k_d*); NaN when none or per run
  double tolerance = 0;             // the "within" band: degrees, or the relative gain band; NaN if none
  std::vector<double> errors;       // one per judged run: wrapped error [deg], or a gain's k_d − k_d*
  std::int64_t hits = 0, judged = 0;  // runs within the band, runs judged
  std::int64_t winding_zero = 0, winding_plus_one = 0, winding_minus_one = 0, winding_other = 0;
};

// No optimum known: NaN value and band, nothing judged.
OptimumError no_optimum();

// Winding number and wrapped error of d = θ − β [deg]: k = ⌈(d − 180)/360⌉, wrap = d − 360 k ∈ (−180, 180].
std::pair<std::int64_t, double> wind(double d_deg);

}  // namespace hmco::summary
