#pragma once
// The scalar reference (a comparison point of DESIGN.md "Performance"): the same model and learning
// rule as the engine (engine/MODEL.md §6.1/§6.2, Algorithm 3 with the §3 estimator, §4 LM/SGA update, §5 termination),
// written plainly the way a careful user would: one run at a time, its state in a small struct,
// std::mt19937_64 + std::normal_distribution for the noise, no SIMD, no batching. It is a
// comparison point for throughput, and — because the random numbers differ — it agrees with the
// engine in distribution only (bench_scalar's scalar_check/* compare the two).
//
// Supported (what the throughput benchmarks use): joystick with the rotation family, uniform twist,
// no human noise, fixed or random start; seesaw with one agent learning kd under action
// exploration. Harmonic/constant α, SGA or LM update, discounted return, update_on_nmax = true.
#include <cstdint>

#include "engine/options.hpp"

namespace hmco::scalar {

struct RunResult {
  double theta_final = 0;           // the learned parameter (joystick θ [rad], seesaw k_dm)
  std::int64_t steps = 0;           // environment steps of the run
  std::int64_t episodes = 0;
  int updates = 0;
  int status = 0;                   // as hmco::Status: 0 converged, 1 max_updates, 2 budget, 3 diverged
};

// One run of `cell` seeded with `seed` (the generator is std::mt19937_64(seed)).
RunResult run_joystick(const CellOptions& cell, std::uint64_t seed);
RunResult run_seesaw(const CellOptions& cell, std::uint64_t seed);

}  // namespace hmco::scalar
