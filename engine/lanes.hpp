#pragma once
// The mutable struct-of-arrays state of a block of lanes (one run per lane), grouped by the stage
// that writes it. What never changes during a run lives in CellOptions; a lane keeps a pointer to
// its cell and copies the few constants its hot loop reads.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/study.hpp"

namespace hmco {

using RowArray = Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ArrayXu8 = Eigen::Array<std::uint8_t, Eigen::Dynamic, 1>;
using ArrayXi64 = Eigen::Array<std::int64_t, Eigen::Dynamic, 1>;
using ArrayXu64 = Eigen::Array<std::uint64_t, Eigen::Dynamic, 1>;

// One learning agent's policy and co-adaptation estimator over all lanes (rows = lanes).
struct AgentLanes {
  int params = 0;                   // H of this agent
  int offset = 0;                   // first column of this agent in the run's `param` dimension
  bool fisher_needed = false;       // natural-gradient update

  // Policy (written by updates).
  RowArray theta;                   // θ [engine units] (lanes × H)
  Eigen::ArrayXd sigma;             // exploration variance Σ (lanes)
  Eigen::ArrayXd sigma_sqrt;        // √Σ, the sampling std (lanes)

  // Episode (written by the scenario step).
  RowArray score;                   // z = Σ_k ∇_θ log π(a_k|s_k) of the current episode (lanes × H)

  // Loop sums (written at episode end; engine/MODEL.md §3).
  RowArray sum_z2g;                 // Σ_i z_ih² G_i (lanes × H)
  RowArray sum_z2;                  // Σ_i z_ih² (lanes × H)
  RowArray sum_zg;                  // Σ_i z_ih G_i (lanes × H)
  RowArray sum_z;                   // Σ_i z_ih (lanes × H)
  RowArray sum_z2g2;                // Σ_i z_ih² G_i² (lanes × H)
  RowArray sum_zzt;                 // Σ_i z_i z_iᵀ, row-major H×H per lane (lanes × H²), natural only
  Eigen::ArrayXi loop_episodes;     // N of the current loop (lanes)
  Eigen::ArrayXd loop_return_sum;   // Σ_i G_i (lanes)
  Eigen::ArrayXd loop_length_sum;   // Σ_i K_i, episode lengths (lanes)
  Eigen::ArrayXd loop_zeta_sum;     // Σ ζ_t over the loop's steps (lanes), a scenario with records_zeta

  // Update bookkeeping (written by updates).
  Eigen::ArrayXi updates;           // t, updates applied (lanes)
  Eigen::ArrayXi calm_updates;      // consecutive updates with max|Δθ| ≤ theta_tol (lanes)
  std::vector<Status> status;       // kPending while learning (lanes)
  ArrayXu8 loop_ready;              // loop ended, waiting for the others (sync = true) (lanes)
};

// A block of lanes advanced in lockstep by one task.
struct Lanes {
  int count = 0;                    // lanes in the block
  std::uint64_t seed = 0;           // study seed (the Philox key)

  // Assignment (written when a lane takes a run from the queue).
  std::vector<const CellOptions*> cell;  // configuration of the lane's run (lanes)
  ArrayXu8 active;                  // 1 while the lane holds an unfinished run (lanes)
  ArrayXu64 stream_id;              // Philox stream of the lane's run (lanes)

  // Episode (written by the step loop).
  ArrayXu64 run_steps;              // environment steps of the run so far = draw position (lanes)
  Eigen::ArrayXi episode_steps;     // k, steps of the current episode (lanes)
  Eigen::ArrayXd episode_return;    // G accumulated so far (lanes)
  Eigen::ArrayXd discount;          // γ^k for the discounted return (lanes)
  Eigen::ArrayXd gamma;             // γ of the lane's cell (lanes)
  Eigen::ArrayXi horizon;           // K of the lane's cell (lanes)
  Eigen::ArrayXd thesis_return;     // 1.0 = R ← r + γR (Algorithm 3 line 8), 0.0 = discounted (lanes)

  // Scenario outputs of the last step (written by Scenario::step).
  Eigen::ArrayXd reward;            // r_{k+1} (lanes)
  ArrayXu8 done;                    // episode ended by the scenario (target reached, fall) (lanes)
  Eigen::ArrayXd zeta;              // damping ratio ζ_t applied at the step; 0 where undefined (lanes)

  std::vector<AgentLanes> agents;   // learning agents, same layout in every cell of a study

  // Run totals.
  ArrayXi64 run_episodes;           // episodes of the run so far (lanes)
  Eigen::ArrayXi run_skipped;       // loops discarded (update_on_nmax = false) (lanes)
  std::vector<RunRecord> record;    // the run's traces, filled as it goes (lanes)
};

// A block of `count` lanes shaped for `study` (its agents' parameter counts), all inactive.
Lanes make_lanes(const Study& study, int count);

}  // namespace hmco
