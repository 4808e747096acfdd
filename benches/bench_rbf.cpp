// env_step_rbf/H:H/support:R/path:P — ns per env-step of the joystick's rbf family (H = n²,
// n ∈ {1, 4, 16, 32}) against the rotation family, one thread, 256 lanes, thesis settings (K = 50,
// bench_common.hpp) with fixed-length loops as env_step's. Through run_study, so the time is the
// full inner loop (sampling, features, θ(p), score, estimator folding, updates). support 0 = dense
// features, 3 = compact support of 3 grid spacings (agents.<name>.rbf_support). path 1 = the vector
// path (default), path 0 = the scalar per-lane path it replaced (HMCO_RBF_PATH=reference; dense
// only; at H = 1 both paths are the rotation path, engine/MODEL.md §6.1). Items = env-steps, so 1/items_per_second is the time per env-step; the rotation row
// env_step_rbf/rotation runs in the same process, so ratios are measured in one run.
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "benches/bench_common.hpp"

namespace hmco::bench {
namespace {

constexpr int kLanes = 256;
constexpr int kRuns = 512;     // 2 runs per lane, so lanes refill once
constexpr int kUpdates = 4;   // per run: ~2000 env-steps, so the O(lanes·H) block set-up is amortised

Study rbf_study(int grid, double support) {
  CellOptions c = joystick_cell(kUpdates, grid);
  c.learning.n_min = c.learning.n_max = kLoopEpisodes;
  if (grid > 0) c.agents[0].rbf_support = support;
  return single_cell_study(c, kRuns);
}

void run(benchmark::State& state, const Study& study, bool reference) {
  if (reference) setenv("HMCO_RBF_PATH", "reference", 1);
  const std::vector<std::int64_t> runs = all_runs(study);
  std::int64_t steps = 0;
  for (auto _ : state) steps += run_discarding(study, runs, 1, kLanes).env_steps;
  unsetenv("HMCO_RBF_PATH");
  state.SetItemsProcessed(steps);
}

void BM_Rbf(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0));
  const double support = static_cast<double>(state.range(1));
  const bool vector_path = state.range(2) != 0;
  int grid = 1;
  while (grid * grid < h) ++grid;
  const Study study = rbf_study(grid, support);
  run(state, study, !vector_path);
  state.counters["H"] = h;
  state.counters["support"] = support;
  state.counters["vector_path"] = vector_path;
}

void BM_Rotation(benchmark::State& state) {
  const Study study = rbf_study(0, 0.0);
  run(state, study, false);
  state.counters["H"] = 1;
}

void rows(benchmark::internal::Benchmark* b) {
  b->ArgNames({"H", "support", "path"});
  for (int h : {1, 16, 256, 1024}) {
    b->Args({h, 0, 1});
    b->Args({h, 0, 0});
    if (h > 16) b->Args({h, 3, 1});  // at H ≤ 16 (n ≤ 4) a 3-spacing window is the whole grid
  }
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->MinTime(0.3);
}

}  // namespace

BENCHMARK(BM_Rotation)->Name("env_step_rbf/rotation")->Unit(benchmark::kMillisecond)->UseRealTime()
    ->MeasureProcessCPUTime()->MinTime(0.3);
BENCHMARK(BM_Rbf)->Name("env_step_rbf")->Apply(rows);

}  // namespace hmco::bench

BENCHMARK_MAIN();
