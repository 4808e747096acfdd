// The joystick step kernel, compiled once per instruction-set level (engine/isa.hpp).
#include "engine/scenarios/joystick_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "engine/policy/angle_policy.hpp"
#include "engine/rng.hpp"

namespace hmco {
namespace {

// The joystick step of lanes [begin, end) with ψ given per lane: one branch-free pass over raw
// arrays (no calls, no byte stores) that the compiler vectorises across lanes.
[[gnu::always_inline]] inline void joystick_step_body(int begin, int end, std::uint64_t seed, const std::uint64_t* __restrict stream,
                          const std::uint64_t* __restrict position, const double* __restrict cpsi,
                          const double* __restrict spsi, const double* __restrict sd, const double* __restrict dts,
                          const double* __restrict side, const double* __restrict tx, const double* __restrict ty,
                          double* __restrict cx, double* __restrict cy, double* __restrict reward,
                          double* __restrict remaining2, double* __restrict score_out) {
  for (int lane = begin; lane < end; ++lane) {
    const double px = cx[lane], py = cy[lane];
    const double dx = tx[lane] - px, dy = ty[lane] - py;
    const double dist = std::sqrt(dx * dx + dy * dy);
    // Divisions are never guarded by a branch (that keeps a loop scalar): divide by a safe value, then select.
    const double inv_dist = dist > 0.0 ? 1.0 / (dist > 0.0 ? dist : 1.0) : 0.0;
    const Vec2 d{dx * inv_dist, dy * inv_dist};  // Eq. 5.1, unit speed

    const Philox4x32Block w = draw_block(seed, stream[lane], position[lane], DrawPurpose::kStep0);
    double noise_x, noise_y;
    box_muller(w[0], w[1], &noise_x, &noise_y);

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

#define HMCO_JOYSTICK_KERNEL_ARGS                                                                            \
  int begin, int end, std::uint64_t seed, const std::uint64_t *stream, const std::uint64_t *position,          \
      const double *cpsi, const double *spsi, const double *sd, const double *dts, const double *side,          \
      const double *tx, const double *ty, double *cx, double *cy, double *reward, double *remaining2,           \
      double *score_out
#define HMCO_JOYSTICK_KERNEL_CALL \
  begin, end, seed, stream, position, cpsi, spsi, sd, dts, side, tx, ty, cx, cy, reward, remaining2, score_out

void kernel_baseline(HMCO_JOYSTICK_KERNEL_ARGS) { joystick_step_body(HMCO_JOYSTICK_KERNEL_CALL); }
[[gnu::target("avx2")]] void kernel_avx2(HMCO_JOYSTICK_KERNEL_ARGS) { joystick_step_body(HMCO_JOYSTICK_KERNEL_CALL); }
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] void kernel_avx512(HMCO_JOYSTICK_KERNEL_ARGS) {
  joystick_step_body(HMCO_JOYSTICK_KERNEL_CALL);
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

}  // namespace hmco
