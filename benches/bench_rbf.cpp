// env_step_rbf/H:H/support:R/path:P — ns per env-step of the joystick's rbf family (H = n²,
// n ∈ {1, 4, 16, 32, 64}; dense up to n = 32) against the rotation family, one thread, 256 lanes, thesis settings (K = 50,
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

// env_step_rbf_window/H:H/episodes:N — compact features (R = 3, 49 weights a step) at H up to 4096,
// the engine's default lanes (engine/runner.hpp), 128 runs of 4 updates of N episodes each (K = 50): ns per env-step including the per-update
// O(H) work (gradient, update, trace row of H values) and the block's O(lanes·H) set-up, spread over
// N·K steps per update. Two N in one run separate them: t(N) = t_step + c_update/(N·K), so
// t_step = (10·t(100) − t(10))/9 is the cost of a step (its window) and c_update the cost of an update.
constexpr int kWindowRuns = 128;
void BM_RbfWindow(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), episodes = static_cast<int>(state.range(1));
  int grid = 1;
  while (grid * grid < h) ++grid;
  CellOptions c = joystick_cell(kUpdates, grid);
  c.learning.n_min = c.learning.n_max = episodes;
  c.agents[0].rbf_support = 3.0;
  const Study study = single_cell_study(c, kWindowRuns);
  const std::vector<std::int64_t> runs = all_runs(study);
  std::int64_t steps = 0;
  for (auto _ : state) steps += run_discarding(study, runs, 1, 0).env_steps;
  state.SetItemsProcessed(steps);
  state.counters["H"] = h;
  state.counters["lanes"] = default_lanes_per_thread(study);
}

void rows(benchmark::internal::Benchmark* b) {
  b->ArgNames({"H", "support", "path"});
  for (int h : {1, 16, 256, 1024, 4096}) {
    if (h <= 1024) {  // dense H = 4096 is 4× the dense H = 1024 row's O(H) work: not worth its minutes
      b->Args({h, 0, 1});
      b->Args({h, 0, 0});
    }
    if (h > 16) b->Args({h, 3, 1});  // at H ≤ 16 (n ≤ 4) a 3-spacing window is the whole grid
  }
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->MinTime(0.3);
}

}  // namespace

BENCHMARK(BM_Rotation)->Name("env_step_rbf/rotation")->Unit(benchmark::kMillisecond)->UseRealTime()
    ->MeasureProcessCPUTime()->MinTime(0.3);
BENCHMARK(BM_Rbf)->Name("env_step_rbf")->Apply(rows);
BENCHMARK(BM_RbfWindow)->Name("env_step_rbf_window")->ArgNames({"H", "episodes"})
    ->ArgsProduct({{256, 1024, 4096}, {10, 100}})->Unit(benchmark::kMillisecond)->UseRealTime()
    ->MeasureProcessCPUTime()->MinTime(0.3);

}  // namespace hmco::bench

BENCHMARK_MAIN();
