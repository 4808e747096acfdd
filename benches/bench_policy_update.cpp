// policy_update/K:K/H:H/support:R — time per policy update for the joystick with the `rbf` family
// (H = n², n ∈ {1, 2, 4, 8, 16, 32}), dense (R = 0) or compact features (R = 3 grid spacings: a step
// touches at most 7×7 weights, engine/MODEL.md §6.1), and horizon K: one full co-adaptation loop of N = kEpisodes episodes
// (n_min = n_max, so N is fixed) plus the update, measured as the wall time of a study divided by
// the updates it applied (counter `seconds_per_update`). run_all fits
// log T = a + b log K + c log H over each family's grid: the thesis claims T = O(M·N·max(K, H)); a
// dense H-parameter score costs O(H) per step, which predicts O(M·N·K·H); compact features cost O(1)
// per step and O(H) per update, which predicts O(M·N·K + M·H).
//
// Deviation from the thesis settings, for a clean K axis: reach_radius = 0, so an episode never
// ends early at a reached target and every episode has exactly K steps.
#include <benchmark/benchmark.h>

#include <limits>

#include "benches/bench_common.hpp"

namespace hmco::bench {
namespace {

constexpr int kEpisodes = 20;   // N, fixed
constexpr int kUpdates = 2;     // M per run
constexpr int kLanes = 16;      // runs in flight = runs per study

void BM_PolicyUpdate(benchmark::State& state) {
  const int horizon = static_cast<int>(state.range(0));
  const int params = static_cast<int>(state.range(1));
  const int support = static_cast<int>(state.range(2));
  const int grid = static_cast<int>(std::lround(std::sqrt(params)));
  CellOptions cell = joystick_cell(kUpdates, grid);
  cell.agents[0].rbf_support = support;
  cell.learning.horizon = horizon;
  cell.learning.n_min = cell.learning.n_max = kEpisodes;
  // The smallest positive radius passes the (0, screen] check; its square underflows to 0, so the
  // target is never reached, exactly as with 0.
  joystick_options(cell).reach_radius = std::numeric_limits<double>::denorm_min();
  const Study study = single_cell_study(cell, kLanes);
  const std::vector<std::int64_t> runs = all_runs(study);
  std::int64_t steps = 0, updates = 0;
  for (auto _ : state) {
    const EngineSummary summary = run_discarding(study, runs, 1, kLanes);
    steps += summary.env_steps;
    updates += summary.runs_done * kUpdates;  // every run applies exactly kUpdates (N fixed, no stop)
  }
  state.SetItemsProcessed(steps);
  state.counters["seconds_per_update"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["K"] = horizon;
  state.counters["H"] = params;
  state.counters["support"] = support;
}

void grid(benchmark::internal::Benchmark* b) {
  b->ArgNames({"K", "H", "support"});
  for (int support : {0, 3})
    for (int k : {10, 30, 100, 300, 1000})
      for (int n : {1, 2, 4, 8, 16, 32}) b->Args({k, n * n, support});
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->MinTime(0.2);
}

}  // namespace

BENCHMARK(BM_PolicyUpdate)->Name("policy_update")->Apply(grid);

}  // namespace hmco::bench

BENCHMARK_MAIN();
