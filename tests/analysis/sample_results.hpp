#pragma once
// A small hand-built study and its synthetic run records, shared by the result-file tests and the
// `write_sample_results` program that feeds tests/python. Every value is a closed formula of
// (run, update, param/agent/episode), so C++ and Python tests can both check what was stored:
//   4 cells = twist_deg {10, 50} × start {"fixed", "random"}, 3 replicates → 12 runs;
//   agents machine (theta [rad], w1 [1]) and human (kd [N m s/rad]) → 3 params, 2 agents;
//   max_updates 4, sync → 5 update rows; n_max 2 → 8 episode rows (cells 0–2 record episodes).
//   run r: rows = 1 + r % 5; status r == 7 ? diverged : {converged, max_updates, budget}[r % 3];
//   theta[u][p] = 100 r + 10 u + p + 0.5;  grad[u][p] = −(100 r + 10 u + p) − 0.25 (u ≥ 1, row 0 NaN);
//   return_mean[u] = r + 0.25 u (u ≥ 1);   n_loop_episodes[u] = u == 0 ? 0 : 2;
//   sigma[u][a] = 0.1 (a + 1) + 0.01 u + 1e−4 r;
//   scenario "sample_outputs" (registered by sample_results.cpp) declares two outputs:
//   zeta (per update) = 0.5 + 0.1 u for odd r, none for even r; level_final (per run, only in the
//   cells that record episodes, 0–2 with episodes) = r + 0.75;
//   n_updates = rows − 1; n_episodes = 2 n_updates; n_steps = 50 n_episodes; n_skipped = r % 2;
//   episode_return[i] = r + 0.5 i + 0.125 (i < n_episodes, recording cells only); theta_final = last row.
#include <cstdint>
#include <vector>

#include "analysis/results/run_metadata.hpp"
#include "engine/study.hpp"

namespace hmco::results::testing {

hmco::Study sample_study(bool record_episodes = true);
hmco::RunRecord sample_record(const hmco::Study& study, std::int64_t run);
RunMetadata sample_metadata();
std::vector<std::int64_t> shuffled_runs(std::int64_t runs, std::uint64_t seed);

}  // namespace hmco::results::testing
