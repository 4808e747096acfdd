// The scalar reference as benchmarks, over the same study the engine's env_step benchmarks run
// (bench_common.hpp throughput cells, kThroughputRuns runs), so their env-steps/s compare directly:
//   scalar/joystick, scalar/seesaw     — env-steps/s, one run at a time, one thread.
//   scalar_check/joystick, …/seesaw    — correctness cross-check: the final-θ distribution over
//     kCheckRuns runs of the scalar reference and of the engine agree (mean and standard deviation
//     within 4 standard errors; the RNGs differ, so only distributions can agree). Fails through
//     SkipWithError otherwise, so run_all's JSON shows the error.
#include <benchmark/benchmark.h>

#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include "benches/bench_common.hpp"
#include "benches/scalar_reference/scalar_reference.hpp"

namespace hmco::bench {
namespace {

using ScalarRun = scalar::RunResult (*)(const CellOptions&, std::uint64_t);

void run_scalar(benchmark::State& state, const CellOptions& cell, ScalarRun run) {
  std::int64_t steps = 0, runs_done = 0;
  for (auto _ : state) {
    for (int r = 0; r < kThroughputRuns; ++r) {
      const scalar::RunResult result = run(cell, 1000003ULL * static_cast<std::uint64_t>(r) + 1);
      benchmark::DoNotOptimize(result.theta_final);
      steps += result.steps;
    }
    runs_done += kThroughputRuns;
  }
  state.SetItemsProcessed(steps);
  state.counters["steps_per_run"] = static_cast<double>(steps) / static_cast<double>(runs_done);
}

void BM_ScalarJoystick(benchmark::State& state) { run_scalar(state, joystick_throughput_cell(), &scalar::run_joystick); }
void BM_ScalarSeesaw(benchmark::State& state) { run_scalar(state, seesaw_throughput_cell(), &scalar::run_seesaw); }

struct Moments {
  double mean = 0, sd = 0, steps = 0;
  int n = 0;
};

Moments moments(const std::vector<double>& x, double steps) {
  Moments m;
  m.n = static_cast<int>(x.size());
  for (double v : x) m.mean += v / m.n;
  for (double v : x) m.sd += (v - m.mean) * (v - m.mean) / (m.n - 1);
  m.sd = std::sqrt(m.sd);
  m.steps = steps / m.n;
  return m;
}

constexpr int kCheckRuns = 4000;
constexpr double kCheckZ = 4.0;  // two-sided false alarm ≈ 6e-5 per statistic

void cross_check(benchmark::State& state, const CellOptions& cell, ScalarRun run) {
  for (auto _ : state) {
    const Study study = single_cell_study(cell, kCheckRuns, /*seed=*/7);
    std::vector<double> engine_theta;
    std::vector<std::int64_t> engine_steps(1, 0);
    EngineSummary summary;
    std::mutex guard;
    run_study(study, all_runs(study), EngineOptions{1, 512},
              [&](RunRecord&& rec) {
                std::lock_guard<std::mutex> lock(guard);
                engine_theta.push_back(rec.theta_final.at(0));
              },
              nullptr, &summary);
    std::vector<double> scalar_theta;
    double scalar_steps = 0;
    for (int r = 0; r < kCheckRuns; ++r) {
      const scalar::RunResult res = run(cell, 7777ULL + static_cast<std::uint64_t>(r));
      scalar_theta.push_back(res.theta_final);
      scalar_steps += static_cast<double>(res.steps);
    }
    const Moments e = moments(engine_theta, static_cast<double>(summary.env_steps));
    const Moments s = moments(scalar_theta, scalar_steps);
    // Mean: Welch z. SD: log-ratio with se ≈ sqrt(1/(2(n1−1)) + 1/(2(n2−1))) (normal approximation).
    const double z_mean = (e.mean - s.mean) / std::sqrt(e.sd * e.sd / e.n + s.sd * s.sd / s.n);
    const double z_sd = std::log(e.sd / s.sd) / std::sqrt(0.5 / (e.n - 1) + 0.5 / (s.n - 1));
    state.counters["engine_mean"] = e.mean;
    state.counters["scalar_mean"] = s.mean;
    state.counters["engine_sd"] = e.sd;
    state.counters["scalar_sd"] = s.sd;
    state.counters["z_mean"] = z_mean;
    state.counters["z_sd"] = z_sd;
    state.counters["engine_steps_per_run"] = e.steps;
    state.counters["scalar_steps_per_run"] = s.steps;
    if (!(std::fabs(z_mean) <= kCheckZ && std::fabs(z_sd) <= kCheckZ)) {
      state.SkipWithError(("final theta distributions differ: z_mean = " + std::to_string(z_mean) +
                           ", z_sd = " + std::to_string(z_sd))
                              .c_str());
    }
  }
}

void BM_CheckJoystick(benchmark::State& state) { cross_check(state, joystick_throughput_cell(), &scalar::run_joystick); }
void BM_CheckSeesaw(benchmark::State& state) { cross_check(state, seesaw_throughput_cell(), &scalar::run_seesaw); }

}  // namespace

BENCHMARK(BM_ScalarJoystick)->Name("scalar/joystick")->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()
    ->MinWarmUpTime(0.1)->MinTime(0.5);
BENCHMARK(BM_ScalarSeesaw)->Name("scalar/seesaw")->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()
    ->MinWarmUpTime(0.1)->MinTime(0.5);
BENCHMARK(BM_CheckJoystick)->Name("scalar_check/joystick")->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CheckSeesaw)->Name("scalar_check/seesaw")->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);

}  // namespace hmco::bench

BENCHMARK_MAIN();
