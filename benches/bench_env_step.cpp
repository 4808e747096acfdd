// env_step/<scenario>/lanes:B — env-steps/s of the full inner loop (Philox sampling, environment
// step, reward, return and score accumulation, estimator folding at episode ends, SE convergence
// tests, policy updates, run refill) on one thread, through the engine's one entry point
// `run_study(…, EngineOptions{1, B})`. Items = EngineSummary::env_steps (active lane-steps only:
// the lockstep tail where lanes idle is paid for but not counted).
//
// Every lane count simulates the same study (same runs, same seed), and a run's result does not
// depend on the lane count, so every benchmark does exactly the same env steps: the lane scan
// compares like with like. Runs = 2× the largest lane count; runs have a
// fixed length (bench_common.hpp), so lanes refill in step and the idle tail stays small.
#include <benchmark/benchmark.h>

#include "benches/bench_common.hpp"

namespace hmco::bench {
namespace {


void run_env_step(benchmark::State& state, const Study& study) {
  const int lanes = static_cast<int>(state.range(0));
  const std::vector<std::int64_t> runs = all_runs(study);
  std::int64_t steps = 0, runs_done = 0;
  for (auto _ : state) {
    const EngineSummary summary = run_discarding(study, runs, 1, lanes);
    steps += summary.env_steps;
    runs_done += summary.runs_done;
  }
  state.SetItemsProcessed(steps);
  state.counters["steps_per_run"] = static_cast<double>(steps) / static_cast<double>(runs_done);
  state.counters["lanes"] = lanes;
}

void BM_EnvStepJoystick(benchmark::State& state) {
  static const Study study = single_cell_study(joystick_throughput_cell(), kThroughputRuns);
  run_env_step(state, study);
}

void BM_EnvStepSeesaw(benchmark::State& state) {
  static const Study study = single_cell_study(seesaw_throughput_cell(), kThroughputRuns);
  run_env_step(state, study);
}

void lane_counts(benchmark::internal::Benchmark* b) {
  b->ArgName("lanes");
  for (int lanes : {1, 8, 64, 512, 4096}) b->Arg(lanes);
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->MinWarmUpTime(0.1)->MinTime(0.5);
}

}  // namespace

BENCHMARK(BM_EnvStepJoystick)->Name("env_step/joystick")->Apply(lane_counts);
BENCHMARK(BM_EnvStepSeesaw)->Name("env_step/seesaw")->Apply(lane_counts);

}  // namespace hmco::bench

BENCHMARK_MAIN();
