// rbf_bound/<part>/H:H/lanes:L — the floor under the dense rbf path's cost per env-step: only the
// arithmetic that a dense step cannot avoid, with the engine's own functions and data layout
// (engine/policy/rbf_field.hpp), and nothing else (no environment, no sampling, no estimator):
//   field  θ(p) = gxᵀ W gy for every lane (rbf_field_value; W is the lane's n×n weights),
//   score  z += s·gx gyᵀ, buffered kRbfScoreBatch steps per lane (rbf_add_scores),
//   exp    the 2n raw features of both axes across lanes (rbf_raw_feature, as the prepare pass).
// Lanes 4 keep every lane's W and z in L1/L2; 16 is the default block at H = 1024 (engine/runner.hpp);
// 256 is what bench_rbf uses (W and z then stream from L3 each step). Items = lane-steps, so 1/items_per_second is ns per
// env-step that the part alone costs: env_step_rbf's dense rows can be no faster than field + score
// + exp. Kernels are compiled per ISA level like the engine's and the active level is used.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "engine/isa.hpp"
#include "engine/policy/rbf_field.hpp"

namespace hmco::bench {
namespace {

struct Lanes {
  int n = 0, lanes = 0;
  std::vector<double> w, z, features, scores, x, spacing, inv2w2, radius2, first, g, sum, psi;
  Lanes(int grid, int count) : n(grid), lanes(count) {
    const std::int64_t h = static_cast<std::int64_t>(n) * n;
    w.resize(lanes * h);
    z.assign(lanes * h, 0.0);
    features.resize(static_cast<std::size_t>(lanes) * kRbfScoreBatch * 2 * n);
    scores.resize(static_cast<std::size_t>(lanes) * kRbfScoreBatch);
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.001 * static_cast<double>(i % 997);
    for (std::size_t i = 0; i < features.size(); ++i) features[i] = 1.0 / (1.0 + static_cast<double>(i % 61));
    for (std::size_t i = 0; i < scores.size(); ++i) scores[i] = 0.01 * static_cast<double>(i % 13) - 0.06;
    const double s = rbf_spacing(n, 70.0);
    x.resize(lanes);
    for (int l = 0; l < lanes; ++l) x[l] = 0.27 * l;
    spacing.assign(lanes, s);
    inv2w2.assign(lanes, rbf_inv_two_width2(s));
    radius2.assign(lanes, rbf_radius2(0.0, s));
    first.assign(lanes, 0.0);
    g.resize(static_cast<std::size_t>(lanes) * n);
    sum.assign(lanes, 0.0);
    psi.assign(lanes, 0.0);
  }
};

// One batch: kRbfScoreBatch steps of θ(p) for every lane, then every lane's buffered scores. W: the
// level's register width in doubles (rbf_field.hpp), as the engine's kernels pass it.
template <int W>
[[gnu::always_inline]] inline void field_and_score(Lanes& a, bool field, bool score) {
  const int n = a.n;
  const std::int64_t h = static_cast<std::int64_t>(n) * n, two_n = 2 * static_cast<std::int64_t>(n);
  if (field)
    for (int k = 0; k < kRbfScoreBatch; ++k)
      for (int lane = 0; lane < a.lanes; ++lane) {
        const double* f = a.features.data() + (static_cast<std::int64_t>(lane) * kRbfScoreBatch + k) * two_n;
        a.psi[lane] -= rbf_field_value<W>(a.w.data() + lane * h, n, n, 0, 0, f, f + n);
      }
  if (score)
    for (int lane = 0; lane < a.lanes; ++lane)
      rbf_add_scores<W>(a.z.data() + lane * h, n, kRbfScoreBatch,
                     a.features.data() + static_cast<std::int64_t>(lane) * kRbfScoreBatch * two_n,
                     a.scores.data() + static_cast<std::int64_t>(lane) * kRbfScoreBatch);
}

// Centre t's raw features across lanes (restrict arguments: the form GCC vectorises, as the
// engine's rbf_feature_row).
[[gnu::always_inline]] inline void feature_row(int lanes, const double* __restrict sp, const double* __restrict w2,
                                               const double* __restrict r2, const double* __restrict f0,
                                               const double* __restrict x, int t, double* __restrict g,
                                               double* __restrict sum) {
  for (int lane = 0; lane < lanes; ++lane) {
    const double e = rbf_raw_feature(sp[lane], w2[lane], r2[lane], f0[lane] + t, x[lane]);
    g[lane] = e;
    sum[lane] += e;
  }
}

// One step's 2n raw features per lane (both axes at the same cursor coordinate: the same work).
[[gnu::always_inline]] inline void features(Lanes& a) {
  for (int axis = 0; axis < 2; ++axis)
    for (int t = 0; t < a.n; ++t)
      feature_row(a.lanes, a.spacing.data(), a.inv2w2.data(), a.radius2.data(), a.first.data(), a.x.data(), t,
                  a.g.data() + static_cast<std::int64_t>(t) * a.lanes, a.sum.data());
}

#define HMCO_BOUND_KERNELS(suffix, target, width)                                                           \
  target void batch_##suffix(Lanes& a, bool field, bool score) { field_and_score<width>(a, field, score); } \
  target void features_##suffix(Lanes& a) { features(a); }
HMCO_BOUND_KERNELS(baseline, , 2)
HMCO_BOUND_KERNELS(avx2, [[gnu::target("avx2")]], 4)
HMCO_BOUND_KERNELS(avx512, [[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]], 8)
#undef HMCO_BOUND_KERNELS

void batch(Lanes& a, bool field, bool score) {
  switch (active_isa()) {
    case Isa::kAvx512: return batch_avx512(a, field, score);
    case Isa::kAvx2: return batch_avx2(a, field, score);
    case Isa::kBaseline: break;
  }
  batch_baseline(a, field, score);
}

void feature_step(Lanes& a) {
  switch (active_isa()) {
    case Isa::kAvx512: return features_avx512(a);
    case Isa::kAvx2: return features_avx2(a);
    case Isa::kBaseline: break;
  }
  features_baseline(a);
}

enum Part { kField = 0, kScore = 1, kFieldAndScore = 2, kExp = 3 };

void BM_Bound(benchmark::State& state) {
  const Part part = static_cast<Part>(state.range(0));
  const int h = static_cast<int>(state.range(1));
  int n = 1;
  while (n * n < h) ++n;
  Lanes a(n, static_cast<int>(state.range(2)));
  std::int64_t lane_steps = 0;
  for (auto _ : state) {
    if (part == kExp) {
      for (int k = 0; k < kRbfScoreBatch; ++k) feature_step(a);
    } else {
      batch(a, part != kScore, part != kField);
    }
    benchmark::DoNotOptimize(a.psi.data());
    benchmark::DoNotOptimize(a.z.data());
    benchmark::DoNotOptimize(a.sum.data());
    benchmark::ClobberMemory();
    lane_steps += static_cast<std::int64_t>(kRbfScoreBatch) * a.lanes;
  }
  state.SetItemsProcessed(lane_steps);
  state.counters["H"] = n * n;
  state.counters["lanes"] = a.lanes;
}

void rows(benchmark::internal::Benchmark* b) {
  b->ArgNames({"part", "H", "lanes"});
  for (int part : {kField, kScore, kFieldAndScore, kExp})
    for (int h : {256, 1024})
      for (int lanes : {4, 16, 256}) b->Args({part, h, lanes});
  b->MeasureProcessCPUTime()->UseRealTime()->MinTime(0.3);
}

}  // namespace

// part: 0 field, 1 score, 2 field + score, 3 exp.
BENCHMARK(BM_Bound)->Name("rbf_bound")->Apply(rows);

}  // namespace hmco::bench

BENCHMARK_MAIN();
