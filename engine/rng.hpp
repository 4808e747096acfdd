#pragma once
// Counter-based random numbers (engine/MODEL.md §2a). Every run owns the Philox4x32-10 stream keyed by the study
// seed; the counter is (draw position in the run, stream id, purpose), so a number depends only on
// (seed, stream id, position, purpose) and never on the lane, thread or batch that computes it.
// The implementation is our own inline copy of Random123's philox4x32_10 (tested against the
// library's known answers) so that the compiler can inline and vectorise it across lanes.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "engine/fast_math.hpp"

namespace hmco {

// What a block of four 32-bit words is for; one purpose never reuses another's numbers.
enum class DrawPurpose : std::uint32_t {
  kStep0 = 0,         // exploration normals: amortised blocks (position = block index, see
                      // amortized_normals.hpp), or block 0 of a step (position = step) otherwise
  kStep1 = 1,         // further per-step blocks of exploration normals (kStep0 + b, position = step)
  kHumanNoise = 15,   // other per-step noise, e.g. a human's (position = step); a scenario may
                      // also take it from the unused words of its kStep0 block
  kEpisodeStart = 16, // start state of an episode
  kTarget = 17,       // a mid-episode event, e.g. a new target after a reached one
  kRunStart = 18,     // initial state of a run
  kDesign = 19,       // a study design's points (studies/config/design_draws.hpp), keyed by design.seed
};

// Block b (0, 1, …) of a step's exploration normals: four normals per block.
inline DrawPurpose step_block(int b) { return static_cast<DrawPurpose>(static_cast<std::uint32_t>(b)); }

using Philox4x32Block = std::array<std::uint32_t, 4>;

// Philox4x32 with 10 rounds (Salmon et al., SC'11), identical to r123::Philox4x32_R<10>.
// Written on 32-bit words with widening 32×32→64 products, the form GCC vectorises across lanes
// even on baseline SSE2 (pmuludq); a 64-bit-word version does not vectorise there.
inline Philox4x32Block philox4x32_10(Philox4x32Block ctr, std::array<std::uint32_t, 2> key) {
  constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;
  constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;
#pragma GCC unroll 10
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = static_cast<std::uint64_t>(ctr[0]) * kM0;
    const std::uint64_t p1 = static_cast<std::uint64_t>(ctr[2]) * kM1;
    ctr = {static_cast<std::uint32_t>(p1 >> 32) ^ ctr[1] ^ key[0], static_cast<std::uint32_t>(p1),
           static_cast<std::uint32_t>(p0 >> 32) ^ ctr[3] ^ key[1], static_cast<std::uint32_t>(p0)};
    key[0] += kW0;
    key[1] += kW1;
  }
  return ctr;
}

// The same function with each 32-bit word held in a 64-bit integer (< 2³²). Same words, bit for bit
// (tests/engine/test_rng.cpp); the form AVX-512 vectorises best: on 64-bit lanes the widening product
// is one vpmuludq and no words are packed or unpacked (measured 2.1× the 32-bit form's blocks per
// second there; slower than it under AVX2 and SSE2, which keep the 32-bit form).
using Philox4x32Wide = std::array<std::uint64_t, 4>;
inline Philox4x32Wide philox4x32_10_wide(Philox4x32Wide ctr, std::uint64_t key0, std::uint64_t key1) {
  constexpr std::uint64_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;
  constexpr std::uint64_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u, kLow = 0xFFFFFFFFu;
#pragma GCC unroll 10
  for (int round = 0; round < 10; ++round) {
    const std::uint64_t p0 = (ctr[0] & kLow) * kM0;
    const std::uint64_t p1 = (ctr[2] & kLow) * kM1;
    ctr = {(p1 >> 32) ^ ctr[1] ^ key0, p1 & kLow, (p0 >> 32) ^ ctr[3] ^ key1, p0 & kLow};
    key0 = (key0 + kW0) & kLow;
    key1 = (key1 + kW1) & kLow;
  }
  return ctr;
}

// The four words of draw `position` of the stream (seed, stream_id) for `purpose`.
inline Philox4x32Block draw_block(std::uint64_t seed, std::uint64_t stream_id, std::uint64_t position,
                                  DrawPurpose purpose) {
  const Philox4x32Block ctr = {static_cast<std::uint32_t>(position), static_cast<std::uint32_t>(position >> 32),
                               static_cast<std::uint32_t>(stream_id),
                               static_cast<std::uint32_t>(purpose) | (static_cast<std::uint32_t>(stream_id >> 32) << 8)};
  return philox4x32_10(ctr, {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
}

// draw_block's words, each in a 64-bit integer (philox4x32_10_wide).
inline Philox4x32Wide draw_block_wide(std::uint64_t seed, std::uint64_t stream_id, std::uint64_t position,
                                      DrawPurpose purpose) {
  constexpr std::uint64_t kLow = 0xFFFFFFFFu;
  const Philox4x32Wide ctr = {position & kLow, position >> 32, stream_id & kLow,
                              static_cast<std::uint64_t>(purpose) | (((stream_id >> 32) << 8) & kLow)};
  return philox4x32_10_wide(ctr, seed & kLow, seed >> 32);
}

// The block in the form an ISA level vectorises best: kWide (64-bit words) at AVX-512, else 32-bit.
template <bool kWide>
[[gnu::always_inline]] inline auto draw_block_for(std::uint64_t seed, std::uint64_t stream_id, std::uint64_t position,
                                                  DrawPurpose purpose) {
  if constexpr (kWide) return draw_block_wide(seed, stream_id, position, purpose);
  else return draw_block(seed, stream_id, position, purpose);
}

// Uniform on the open interval (0, 1): (x + 1/2)·2⁻³², never 0 or 1, so log() is always finite,
// from a Philox word x < 2³² held as a double (small_uint_to_double's exact value, as
// engine/philox_lanes.hpp gives it) or as an integer (either form).
inline double uniform_open_of_word(double word) { return (word + 0.5) * 0x1p-32; }
inline double uniform_open(std::uint64_t x) { return uniform_open_of_word(small_uint_to_double(x)); }
// The turn t = x·2⁻³² ∈ [0, 1) of Box–Muller's angle 2π·t, from the word as a double.
inline double turns_of_word(double word) { return word * 0x1p-32; }

// Two independent standard normals by the Box–Muller transform from two words, branch-free and
// with our own log and sincos (fast_math.hpp) so it vectorises and gives the same bits on every
// CPU. With 32-bit uniforms the largest magnitude is √(−2 ln 2⁻³³) ≈ 6.8σ; the truncated tail has
// probability < 1e-11.
// The same from the two words' uniforms: u = uniform_open(a), t = turns_of_word(b).
inline void box_muller_uniforms(double u, double t, double* n0, double* n1) {
  const double radius = std::sqrt(-2.0 * log_unit(u));
  double sine, cosine;
  sincos_turns(t, &sine, &cosine);  // angle 2π·t, t ∈ [0, 1)
  *n0 = radius * cosine;
  *n1 = radius * sine;
}
inline void box_muller(std::uint64_t a, std::uint64_t b, double* n0, double* n1) {  // a, b < 2³²: Philox words
  box_muller_uniforms(uniform_open(a), turns_of_word(small_uint_to_double(b)), n0, n1);
}

}  // namespace hmco
