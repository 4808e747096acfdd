// The joystick step kernel and its finish, compiled once per instruction-set level (engine/isa.hpp).
// This file is built with -fschedule-insns (engine/CMakeLists.txt): the passes' long floating-point
// chains (log, sincos) gain from interleaving, the same operations in another order.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/fast_math.hpp"
#include "engine/philox_lanes.hpp"
#include "engine/policy/angle_policy.hpp"
#include "engine/rng.hpp"
#include "engine/scenarios/joystick/joystick_kernel.hpp"

namespace hmco {
namespace {

// Lanes per chunk of the step kernel's passes: the passes' scratch lives on the stack.
constexpr int kStepChunk = 128;

// Pass 1 of the step: words 0 and 1 of the step's Philox block per lane, as doubles
// (engine/philox_lanes.hpp; the lanes after the last whole vector by draw_block).
template <Isa kIsa>
[[gnu::always_inline]] inline void step_words(int n, std::uint64_t seed, const std::uint64_t* __restrict stream,
                                              const std::uint64_t* __restrict position, double* __restrict word0,
                                              double* __restrict word1) {
  int i = 0;
  if constexpr (kIsa == Isa::kAvx512) i = philox_words01_avx512(n, seed, stream, position, DrawPurpose::kStep0, word0, word1);
  else if constexpr (kIsa == Isa::kAvx2) i = philox_words01_avx2(n, seed, stream, position, DrawPurpose::kStep0, word0, word1);
  else i = philox_words01_sse2(n, seed, stream, position, DrawPurpose::kStep0, word0, word1);
  for (; i < n; ++i) {
    const Philox4x32Block w = draw_block(seed, stream[i], position[i], DrawPurpose::kStep0);
    word0[i] = small_uint_to_double(w[0]);
    word1[i] = small_uint_to_double(w[1]);
  }
}

// Pass 2: the Box–Muller pair from those words, as box_muller forms it (rng.hpp).
[[gnu::always_inline]] inline void step_normals(int n, const double* __restrict word0, const double* __restrict word1,
                                                double* __restrict noise_x, double* __restrict noise_y) {
  for (int i = 0; i < n; ++i)
    box_muller_uniforms(uniform_open_of_word(word0[i]), turns_of_word(word1[i]), &noise_x[i], &noise_y[i]);
}

// Pass 3: the environment step of lanes with their normals given.
[[gnu::always_inline]] inline void step_move(int n, const double* __restrict noise_xs, const double* __restrict noise_ys,
                          const double* __restrict cpsi,
                          const double* __restrict spsi, const double* __restrict sd, const double* __restrict dts,
                          const double* __restrict side, const double* __restrict tx, const double* __restrict ty,
                          double* __restrict cx, double* __restrict cy, double* __restrict reward,
                          double* __restrict remaining2, double* __restrict score_out) {
  for (int lane = 0; lane < n; ++lane) {
    const double px = cx[lane], py = cy[lane];
    const double dx = tx[lane] - px, dy = ty[lane] - py;
    const double dist = std::sqrt(dx * dx + dy * dy);
    // Divisions are never guarded by a branch (that keeps a loop scalar): divide by a safe value, then select.
    const double inv_dist = dist > 0.0 ? 1.0 / (dist > 0.0 ? dist : 1.0) : 0.0;
    const Vec2 d{dx * inv_dist, dy * inv_dist};  // Eq. 5.1, unit speed
    const double noise_x = noise_xs[lane], noise_y = noise_ys[lane];

    const double c = cpsi[lane], s = spsi[lane];
    const Vec2 mean = angle_policy_mean(c, s, d);  // μ = R(ψ) d, Eq. 5.3
    const double ax = mean.x + sd[lane] * noise_x, ay = mean.y + sd[lane] * noise_y;

    const double l = side[lane];
    const double nx = std::min(std::max(px + dts[lane] * ax, 0.0), l);  // Eq. 5.4, walls clamp
    const double ny = std::min(std::max(py + dts[lane] * ay, 0.0), l);
    const double mx = nx - px, my = ny - py;
    const double moved = std::sqrt(mx * mx + my * my);
    const double ex = tx[lane] - nx, ey = ty[lane] - ny;
    const double new_dist2 = ex * ex + ey * ey;
    const double gain = (dist - std::sqrt(new_dist2)) / (moved > 1e-12 ? moved : 1.0);
    reward[lane] = moved > 1e-12 ? 1.0 + gain : 0.0;  // Eq. 5.5; pinned (no motion) earns 0
    remaining2[lane] = new_dist2;
    cx[lane] = nx;
    cy[lane] = ny;
    // ∂ log π/∂θ = (∂μ/∂θ)ᵀ (a − μ)/Σ with a − μ = √Σ·ε.
    const double inv_sd = 1.0 / sd[lane];
    score_out[lane] = angle_policy_score(c, s, d, {noise_x * inv_sd, noise_y * inv_sd});
  }
}

// The joystick step of lanes [begin, end) with ψ given per lane: branch-free passes over raw
// arrays (no calls, no byte stores) that the compiler vectorises across lanes. Three passes per
// chunk, not one loop: one lane's work is a dependency chain of ~300 vector instructions (Philox's
// ten rounds, then log, sqrt, the move's sqrt and divisions), longer than the out-of-order window,
// so a single loop waits on latency; short passes let several chunks of lanes overlap.
template <Isa kIsa>
[[gnu::always_inline]] inline void joystick_step_body(int begin, int end, std::uint64_t seed, const std::uint64_t* __restrict stream,
                          const std::uint64_t* __restrict position, const double* __restrict cpsi,
                          const double* __restrict spsi, const double* __restrict sd, const double* __restrict dts,
                          const double* __restrict side, const double* __restrict tx, const double* __restrict ty,
                          double* __restrict cx, double* __restrict cy, double* __restrict reward,
                          double* __restrict remaining2, double* __restrict score_out) {
  alignas(64) double word0[kStepChunk], word1[kStepChunk], noise_x[kStepChunk], noise_y[kStepChunk];
  for (int first = begin; first < end; first += kStepChunk) {
    const int n = std::min(kStepChunk, end - first);
    step_words<kIsa>(n, seed, stream + first, position + first, word0, word1);
    step_normals(n, word0, word1, noise_x, noise_y);
    step_move(n, noise_x, noise_y, cpsi + first, spsi + first, sd + first, dts + first, side + first, tx + first,
              ty + first, cx + first, cy + first, reward + first, remaining2 + first, score_out + first);
  }
}

#define HMCO_JOYSTICK_KERNEL_ARGS                                                                            \
  int begin, int end, std::uint64_t seed, const std::uint64_t *stream, const std::uint64_t *position,          \
      const double *cpsi, const double *spsi, const double *sd, const double *dts, const double *side,          \
      const double *tx, const double *ty, double *cx, double *cy, double *reward, double *remaining2,           \
      double *score_out
#define HMCO_JOYSTICK_KERNEL_CALL \
  begin, end, seed, stream, position, cpsi, spsi, sd, dts, side, tx, ty, cx, cy, reward, remaining2, score_out

void kernel_baseline(HMCO_JOYSTICK_KERNEL_ARGS) { joystick_step_body<Isa::kBaseline>(HMCO_JOYSTICK_KERNEL_CALL); }
[[gnu::target("avx2")]] void kernel_avx2(HMCO_JOYSTICK_KERNEL_ARGS) {
  joystick_step_body<Isa::kAvx2>(HMCO_JOYSTICK_KERNEL_CALL);
}
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] void kernel_avx512(HMCO_JOYSTICK_KERNEL_ARGS) {
  joystick_step_body<Isa::kAvx512>(HMCO_JOYSTICK_KERNEL_CALL);
}


[[gnu::always_inline]] inline void finish_body(const double* __restrict remaining2, const double* __restrict reach2,
                                               std::uint8_t* __restrict done, const double* __restrict step_score,
                                               double* __restrict score, int begin, int end) {
  for (int lane = begin; lane < end; ++lane) done[lane] = remaining2[lane] <= reach2[lane];
  if (score != nullptr)
    for (int lane = begin; lane < end; ++lane) score[lane] += step_score[lane];
}

#define HMCO_FINISH_ARGS                                                                                       \
  const double *remaining2, const double *reach2, std::uint8_t *done, const double *step_score, double *score, \
      int begin, int end
#define HMCO_FINISH_CALL remaining2, reach2, done, step_score, score, begin, end
void finish_baseline(HMCO_FINISH_ARGS) { finish_body(HMCO_FINISH_CALL); }
[[gnu::target("avx2")]] void finish_avx2(HMCO_FINISH_ARGS) { finish_body(HMCO_FINISH_CALL); }
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] void finish_avx512(HMCO_FINISH_ARGS) {
  finish_body(HMCO_FINISH_CALL);
}

}  // namespace

void joystick_step_kernel(Isa isa, HMCO_JOYSTICK_KERNEL_ARGS) {
  switch (isa) {
    case Isa::kAvx512: return kernel_avx512(HMCO_JOYSTICK_KERNEL_CALL);
    case Isa::kAvx2: return kernel_avx2(HMCO_JOYSTICK_KERNEL_CALL);
    case Isa::kBaseline: break;
  }
  kernel_baseline(HMCO_JOYSTICK_KERNEL_CALL);
}

void joystick_step_kernel(Isa isa, const JoystickKernelArrays& k, int begin, int end) {
  joystick_step_kernel(isa, begin, end, k.seed, k.stream, k.position, k.cos_psi, k.sin_psi, k.sigma_sqrt, k.dt,
                       k.screen, k.target_x, k.target_y, k.cursor_x, k.cursor_y, k.reward, k.remaining2, k.score);
}

void joystick_finish_kernel(Isa isa, HMCO_FINISH_ARGS) {
  switch (isa) {
    case Isa::kAvx512: return finish_avx512(HMCO_FINISH_CALL);
    case Isa::kAvx2: return finish_avx2(HMCO_FINISH_CALL);
    case Isa::kBaseline: break;
  }
  finish_baseline(HMCO_FINISH_CALL);
}

}  // namespace hmco
