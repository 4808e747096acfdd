#pragma once
// Studies built in code for the benchmarks (the TOML layer is not needed, and benches must not
// depend on tests/). The settings are the thesis' (engine/MODEL.md §8) unless a benchmark says otherwise; every
// deviation is named where it is made.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "engine/runner.hpp"
#include "engine/scenarios/joystick/joystick_builders.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/scenarios/seesaw/seesaw_builders.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"
#include "engine/study.hpp"
#include "engine/study_builders.hpp"

namespace hmco::bench {

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

// Thesis joystick (engine/MODEL.md §8): screen 70, Σ = 0.1, γ = 0.85, K = 50, α₀ = 0.9 harmonic, LM; β = 50°
// (Fig. 5.2). n_min/n_max/SE rule are the engine defaults (10/100/0.1). `max_updates` is the knob
// that sizes a run.
inline CellOptions joystick_cell(int max_updates, int rbf_grid = 0) {
  CellOptions c;
  c.scenario = ScenarioKind::kJoystick;
  joystick_options(c).screen = 70.0;
  joystick_options(c).start_x = joystick_options(c).start_y = 35.0;
  joystick_options(c).twist_rad = joystick_options(c).twist_end_rad = deg(50.0);
  c.learning.horizon = 50;
  c.learning.gamma = 0.85;
  c.learning.update = UpdateRule::kLm;
  c.learning.max_updates = max_updates;
  c.agents.push_back(joystick_agent("machine", 0.0, 0.1, rbf_grid));
  return c;
}

// Thesis seesaw (engine/MODEL.md §8): J = 1, k_ph = 10, k_dh = 0, Σ = 1, γ = 0.95, K = 120, LM, one agent
// learning k_dm from 1 within the thesis box [1, 250].
inline CellOptions seesaw_cell(int max_updates) {
  CellOptions c;
  c.scenario = ScenarioKind::kSeesaw;
  seesaw_options(c).human_kp = 10.0;
  seesaw_options(c).human_kd = 0.0;
  c.learning.horizon = 120;
  c.learning.gamma = 0.95;
  c.learning.update = UpdateRule::kLm;
  c.learning.max_updates = max_updates;
  AgentOptions a = seesaw_agent("machine", {1}, 1.0, 0.0, 1.0);
  a.lower = {1.0};
  a.upper = {250.0};
  c.agents.push_back(a);
  return c;
}

// The cells the throughput benchmarks (engine, scalar reference, NumPy peer) all simulate: thesis
// settings, except that every loop has exactly kLoopEpisodes episodes (n_min = n_max; the SE test
// still runs after every episode) so a run's length is fixed and a study of 8192 runs is ~10⁷ steps.
// At thesis n_max = 100 the SE rule (rel 0.1) almost never fires, so loops would be 100 episodes and
// runs ten times longer; the per-step work is the same.
constexpr int kLoopEpisodes = 10;
constexpr int kThroughputRuns = 8192;  // 2× the largest lane count, so every lane refills once
inline CellOptions joystick_throughput_cell() {
  CellOptions c = joystick_cell(/*max_updates=*/2);
  c.learning.n_min = c.learning.n_max = kLoopEpisodes;
  return c;
}
inline CellOptions seesaw_throughput_cell() {
  CellOptions c = seesaw_cell(/*max_updates=*/1);
  c.learning.n_min = c.learning.n_max = kLoopEpisodes;
  return c;
}


inline std::vector<std::int64_t> all_runs(const Study& study) {
  std::vector<std::int64_t> runs(static_cast<std::size_t>(study.num_runs()));
  std::iota(runs.begin(), runs.end(), 0);
  return runs;
}

// Runs the whole study and discards the records; returns the engine's summary.
inline EngineSummary run_discarding(const Study& study, const std::vector<std::int64_t>& runs, int threads,
                                    int lanes) {
  EngineSummary summary;
  run_study(study, runs, EngineOptions{threads, lanes}, [](RunRecord&&) {}, nullptr, &summary);
  return summary;
}

}  // namespace hmco::bench
