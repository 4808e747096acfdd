#include "engine/runner_kernels.hpp"

namespace hmco {
namespace {

[[gnu::always_inline]] inline void returns_body(int n, const double* __restrict reward, const double* __restrict gamma,
                                                const double* __restrict thesis, double* __restrict episode_return,
                                                double* __restrict discount) {
  for (int lane = 0; lane < n; ++lane) {
    const double r = reward[lane], g = gamma[lane], so_far = episode_return[lane];
    // G ← G + γ^k r (discounted from step 0) or G ← r + γG (Algorithm 3 line 8).
    episode_return[lane] = thesis[lane] != 0.0 ? r + g * so_far : so_far + discount[lane] * r;
    discount[lane] *= g;
  }
}

[[gnu::always_inline]] inline int counters_body(int n, std::int32_t* __restrict steps, const std::int32_t* __restrict horizon,
                                                std::uint64_t* __restrict run_steps,
                                                const std::uint8_t* __restrict active,
                                                const std::uint8_t* __restrict done, int* __restrict ending,
                                                std::uint8_t* __restrict ends_now) {
  int ends = 0;
  for (int lane = 0; lane < n; ++lane) {
    steps[lane] += 1;
    const std::uint8_t e = (active[lane] != 0) & ((done[lane] != 0) | (steps[lane] >= horizon[lane]));
    ends_now[lane] = e;
    ends += e;
  }
  for (int lane = 0; lane < n; ++lane) run_steps[lane] += 1;
  if (ends == 0) return 0;
  // Compacted eight lanes at a time: a step ends few episodes, so most groups of eight flags are
  // zero and skipped with one load; inside a group, write every lane, advance past ending ones.
  int listed = 0, lane = 0;
  for (; lane + 8 <= n && listed < ends; lane += 8) {
    std::uint64_t group;
    __builtin_memcpy(&group, ends_now + lane, sizeof group);
    if (group == 0) continue;
    for (int l = lane; l < lane + 8; ++l) {
      ending[listed] = l;
      listed += ends_now[l];
    }
  }
  for (; lane < n && listed < ends; ++lane) {
    ending[listed] = lane;
    listed += ends_now[lane];
  }
  return listed;
}

[[gnu::always_inline]] inline int bookkeeping_body(const StepBookkeeping& b) {
  returns_body(b.lanes, b.reward, b.gamma, b.thesis_return, b.episode_return, b.discount);
  return counters_body(b.lanes, b.episode_steps, b.horizon, b.run_steps, b.active, b.done, b.ending, b.ends_now);
}

int kernel_baseline(const StepBookkeeping& b) { return bookkeeping_body(b); }
[[gnu::target("avx2")]] int kernel_avx2(const StepBookkeeping& b) { return bookkeeping_body(b); }
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] int kernel_avx512(const StepBookkeeping& b) {
  return bookkeeping_body(b);
}

}  // namespace

int step_bookkeeping(Isa isa, const StepBookkeeping& b) {
  switch (isa) {
    case Isa::kAvx512: return kernel_avx512(b);
    case Isa::kAvx2: return kernel_avx2(b);
    case Isa::kBaseline: break;
  }
  return kernel_baseline(b);
}

}  // namespace hmco
