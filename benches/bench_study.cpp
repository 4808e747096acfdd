// study/threads:T — whole-study throughput (env-steps/s, wall clock) on T worker threads with the
// engine's default lanes (256 per thread). run_all reports parallel efficiency = rate(2)/(2·rate(1))
// from one run of this binary. The study is the thesis joystick with a sweep over the twist
// β ∈ {10°, 50°, 120°} (Figs. 5.2–5.5, 6.1) and the throughput cells' fixed loop length.
#include <benchmark/benchmark.h>

#include "benches/bench_common.hpp"

namespace hmco::bench {
namespace {

Study sweep_study() {
  Study study = single_cell_study(joystick_throughput_cell(), kThroughputRuns / 2);
  study.cells.clear();
  study.cell_index.clear();
  SweepAxis axis;
  axis.key = "scenario.twist_deg";
  axis.variable = "twist_deg";
  int i = 0;
  for (double beta : {10.0, 50.0, 120.0}) {
    CellOptions cell = joystick_throughput_cell();
    joystick_options(cell).twist_rad = joystick_options(cell).twist_end_rad = deg(beta);
    study.cells.push_back(cell);
    study.cell_index.push_back({i++});
    axis.numbers.push_back(beta);
    axis.labels.push_back(std::to_string(beta));
  }
  study.axes.push_back(axis);
  return study;
}

void BM_Study(benchmark::State& state) {
  static const Study study = sweep_study();
  static const std::vector<std::int64_t> runs = all_runs(study);
  const int threads = static_cast<int>(state.range(0));
  std::int64_t steps = 0;
  for (auto _ : state) steps += run_discarding(study, runs, threads, 0).env_steps;
  state.SetItemsProcessed(steps);
  state.counters["threads"] = threads;
}

}  // namespace

BENCHMARK(BM_Study)->Name("study")->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->MeasureProcessCPUTime()->MinWarmUpTime(0.1)->MinTime(0.5);

}  // namespace hmco::bench

BENCHMARK_MAIN();
