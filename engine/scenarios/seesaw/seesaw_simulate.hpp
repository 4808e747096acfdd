#pragma once
// Deterministic rollouts with given parameters and no exploration or human noise: the time
// responses of learned gains (thesis Figs. 5.13, 5.19), through the same dynamics as learning.
#include <vector>

#include "engine/rollout.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"

namespace hmco {

struct SeesawRollout {
  std::vector<double> time;         // t [s] (steps + 1)
  std::vector<double> angle;        // φ [rad] (steps + 1)
  std::vector<double> rate;         // ω [rad/s] (steps + 1)
  std::vector<double> torque;       // total torque applied in the step that ends here [N m]; 0 at t = 0
  std::vector<double> zeta;         // ζ of the applied gains; NaN at t = 0
  std::vector<double> reward;       // r of the step that ends here; NaN at t = 0
};

// Rolls the seesaw of `cell` out for `steps` steps from φ = angle0, ω = 0, every agent applying
// its gains with `theta` (the study's `param` layout) as the learned ones.
SeesawRollout simulate_seesaw(const CellOptions& cell, const std::vector<double>& theta, int steps, double angle0);

// The rollout as `hmco simulate` writes it (analysis/results/FORMAT.md §10): its columns in file
// order, time first.
inline Rollout rollout_columns(const SeesawRollout& r) {
  return {{"time", "time_s", "s", r.time},          {"angle", "angle_rad", "rad", r.angle},
          {"rate", "rate_rad_s", "rad/s", r.rate},  {"torque", "torque_Nm", "N m", r.torque},
          {"zeta", "zeta", "1", r.zeta},            {"reward", "reward", "1", r.reward}};
}

}  // namespace hmco
