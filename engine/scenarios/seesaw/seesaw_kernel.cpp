// The seesaw step kernel (engine/MODEL.md §6.2, thesis Eqs. 5.7–5.14), compiled once per instruction-set level.
#include "engine/scenarios/seesaw/seesaw_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "engine/amortized_normals.hpp"
#include "engine/rng.hpp"
#include "engine/scenarios/seesaw/seesaw_dynamics.hpp"

namespace hmco {
namespace {

template <bool kWide>
[[gnu::always_inline]] inline void draw_normal_pair(int begin, int end, std::uint64_t seed, DrawPurpose block, int word,
                                                    const std::uint64_t* __restrict stream,
                                                    const std::uint64_t* __restrict position,
                                                    double* __restrict first, double* __restrict second) {
  for (int lane = begin; lane < end; ++lane) {
    const auto w = draw_block_for<kWide>(seed, stream[lane], position[lane], block);
    const std::uint64_t a = word == 0 ? w[0] : w[2], b = word == 0 ? w[1] : w[3];
    box_muller(a, b, &first[lane], &second[lane]);
  }
}

// Pair j comes from words (2j mod 4, +1) of step block j/2. kWide: Philox on 64-bit words (rng.hpp).
template <bool kWide>
[[gnu::always_inline]] inline void draw_normals(const SeesawKernelArrays& k, int begin, int end) {
  if (k.amortized)
    return draw_amortized_normals<kWide>(*k.cache, k.normals_per_step, k.seed, k.stream, k.position, begin, end, k.normals,
                                  k.lanes);
  for (int pair = 0; pair < k.normal_pairs; ++pair) {
    double* first = k.normals + static_cast<std::ptrdiff_t>(2 * pair) * k.lanes;
    draw_normal_pair<kWide>(begin, end, k.seed, step_block(pair / 2), 2 * (pair % 2), k.stream, k.position, first,
                     first + k.lanes);
  }
}

// The human's torque −k_ph φ − k_dh ω (+ noise) starts the sums (Eq. 5.10).
[[gnu::always_inline]] inline void start_sums(int begin, int end, const double* __restrict kp,
                                              const double* __restrict kd, const double* __restrict phi,
                                              const double* __restrict omega, const double* __restrict noise,
                                              double* __restrict torque, double* __restrict sum_kp,
                                              double* __restrict sum_kd) {
  for (int lane = begin; lane < end; ++lane) {
    torque[lane] = -kp[lane] * phi[lane] - kd[lane] * omega[lane];
    sum_kp[lane] = kp[lane];
    sum_kd[lane] = kd[lane];
  }
  if (noise)
    for (int lane = begin; lane < end; ++lane) torque[lane] += noise[lane];
}

// One agent's torque, applied gains and score. Action exploration (Eq. 5.11): u ~ N(−k_p φ − k_d ω, Σ),
// ∂μ/∂k = −(φ, ω). Gain exploration: k̃ ~ N(k, Σ I) for the learned gains, ∇ log π = ε/√Σ.
template <bool kLearnsKp, bool kLearnsKd>
[[gnu::always_inline]] inline void add_agent_lanes(int begin, int end, int h, int kp_column, int kd_column,
                                                   const double* __restrict theta, double* __restrict score,
                                                   const double* __restrict sd, const double* __restrict fixed_kp,
                                                   const double* __restrict fixed_kd,
                                                   const double* __restrict by_gain, const double* __restrict eps0,
                                                   const double* __restrict eps1, const double* __restrict phi,
                                                   const double* __restrict omega, double* __restrict torque,
                                                   double* __restrict sum_kp, double* __restrict sum_kd) {
  for (int lane = begin; lane < end; ++lane) {
    const bool gain_space = by_gain[lane] != 0.0;
    const double s = sd[lane], inv_s = 1.0 / sd[lane];
    const double kp_mean = kLearnsKp ? theta[lane * h + kp_column] : fixed_kp[lane];
    const double kd_mean = kLearnsKd ? theta[lane * h + kd_column] : fixed_kd[lane];
    // Gain space: the first learned gain takes ε₀, kd takes ε₁ when both are learned.
    const double eps_kp = eps0[lane];
    const double eps_kd = kLearnsKp ? eps1[lane] : eps0[lane];
    const double kp = kLearnsKp && gain_space ? kp_mean + s * eps_kp : kp_mean;
    const double kd = kLearnsKd && gain_space ? kd_mean + s * eps_kd : kd_mean;
    const double action_noise = gain_space ? 0.0 : s * eps0[lane];
    torque[lane] += -kp * phi[lane] - kd * omega[lane] + action_noise;
    sum_kp[lane] += kp;
    sum_kd[lane] += kd;
    if (kLearnsKp)
      score[lane * h + kp_column] += gain_space ? eps_kp * inv_s : -phi[lane] * eps0[lane] * inv_s;
    if (kLearnsKd)
      score[lane * h + kd_column] += gain_space ? eps_kd * inv_s : -omega[lane] * eps0[lane] * inv_s;
  }
}

template <bool kLearnsKp, bool kLearnsKd>
[[gnu::always_inline]] inline void add_agent(const SeesawKernelArrays& k, const SeesawAgentArrays& a, int begin,
                                             int end) {
  const double* eps0 = k.normals + static_cast<std::ptrdiff_t>(a.first_normal) * k.lanes;
  const double* eps1 = eps0 + (kLearnsKp && kLearnsKd ? k.lanes : 0);
  add_agent_lanes<kLearnsKp, kLearnsKd>(begin, end, a.params, a.kp_column, a.kd_column, a.theta, a.score,
                                        a.sigma_sqrt, a.fixed_kp, a.fixed_kd, a.gain_exploration, eps0, eps1,
                                        k.angle, k.rate, k.torque, k.total_kp, k.total_kd);
}

// ζ from the applied gains (Eq. 5.13), semi-implicit Euler (Eq. 5.8), reward (Eq. 5.14).
// (Loops take restrict-qualified pointer parameters: GCC 12 does not vectorise them through
// restrict locals loaded from a struct.)
[[gnu::always_inline]] inline void advance(int begin, int end, const double* __restrict torque,
                                           const double* __restrict sum_kp, const double* __restrict sum_kd,
                                           const double* __restrict inertia, const double* __restrict dt,
                                           double* __restrict phi, double* __restrict omega,
                                           double* __restrict reward, double* __restrict zeta) {
  for (int lane = begin; lane < end; ++lane) {
    const double z = seesaw_damping_ratio(sum_kp[lane], sum_kd[lane], inertia[lane]);
    double next_phi = phi[lane], next_omega = omega[lane];
    seesaw_advance(inertia[lane], dt[lane], torque[lane], &next_phi, &next_omega);
    phi[lane] = next_phi;
    omega[lane] = next_omega;
    zeta[lane] = z;
    reward[lane] = seesaw_reward(z, next_phi);
  }
}

template <bool kWide>
[[gnu::always_inline]] inline void seesaw_step_body(const SeesawKernelArrays& k, int begin, int end) {
  draw_normals<kWide>(k, begin, end);
  start_sums(begin, end, k.human_kp, k.human_kd, k.angle, k.rate, k.human_torque_noise, k.torque, k.total_kp,
             k.total_kd);
  for (const SeesawAgentArrays& a : k.agents) {
    if (a.kp_column >= 0 && a.kd_column >= 0) add_agent<true, true>(k, a, begin, end);
    else if (a.kp_column >= 0) add_agent<true, false>(k, a, begin, end);
    else if (a.kd_column >= 0) add_agent<false, true>(k, a, begin, end);
    else add_agent<false, false>(k, a, begin, end);
  }
  advance(begin, end, k.torque, k.total_kp, k.total_kd, k.inertia, k.dt, k.angle, k.rate, k.reward, k.zeta);
}

void kernel_baseline(const SeesawKernelArrays& k, int begin, int end) { seesaw_step_body<false>(k, begin, end); }
[[gnu::target("avx2")]] void kernel_avx2(const SeesawKernelArrays& k, int begin, int end) {
  seesaw_step_body<false>(k, begin, end);
}
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] void kernel_avx512(const SeesawKernelArrays& k, int begin,
                                                                           int end) {
  seesaw_step_body<true>(k, begin, end);
}

}  // namespace

void seesaw_step_kernel(Isa isa, const SeesawKernelArrays& arrays, int begin, int end) {
  switch (isa) {
    case Isa::kAvx512: return kernel_avx512(arrays, begin, end);
    case Isa::kAvx2: return kernel_avx2(arrays, begin, end);
    case Isa::kBaseline: break;
  }
  kernel_baseline(arrays, begin, end);
}

}  // namespace hmco
