#pragma once
// Morris elementary effects (Morris 1991; μ* of Campolongo et al. 2007) from r trajectories of
// d + 1 points each (analysis/sensitivity/README.md):
// - y holds f at the points, trajectory-major: point k of trajectory t is y[t (d + 1) + k].
// - steps[t d + k] says how point k + 1 differs from point k: in one factor, by `delta` in the unit
//   cube (±Δ, Δ = p / (2 (p − 1)) for p grid levels); each trajectory moves every factor once.
// - EE = (y_{k+1} − y_k) / delta, so an effect is in units of the outcome per unit-cube range of
//   the factor: a linear f = c·x on [lo, hi] has EE = c (hi − lo).
// - Per factor: μ* = mean |EE|, μ = mean EE, σ = sample standard deviation of EE (n − 1; NaN with
//   fewer than 2 effects) over the trajectories whose two points have finite values; the others
//   are counted in `dropped`.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "analysis/sensitivity/sobol_indices.hpp"

namespace hmco::sensitivity {

struct MorrisStep {
  int factor = 0;      // the factor that changes, in [0, d)
  double delta = 0;    // its signed change in the unit cube, non-zero
};

struct MorrisIndex {
  double mu_star = kNaN, mu = kNaN, sigma = kNaN;
  std::int64_t effects = 0;  // finite elementary effects
  std::int64_t dropped = 0;  // effects left out for a non-finite value
};

struct MorrisResult {
  std::int64_t trajectories = 0;
  std::vector<MorrisIndex> factors;  // d, factor order
};

// The Morris grid step Δ = p / (2 (p − 1)) for p ≥ 2 levels.
double morris_delta(int levels);

// Throws std::invalid_argument when y.size() is not r (d + 1) with r ≥ 2 and d ≥ 1, steps.size() is
// not r d, a step names no factor or has a zero or non-finite delta, or a trajectory moves a
// factor twice (naming the trajectory).
MorrisResult morris_indices(std::span<const double> y, int d, std::span<const MorrisStep> steps);

}  // namespace hmco::sensitivity
