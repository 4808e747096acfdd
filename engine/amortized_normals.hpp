#pragma once
// Exploration normals drawn four per Philox block: when a step needs N normals and N divides 4,
// normal i of run step s is element (s·N + i) mod 4 of block ⌊(s·N + i)/4⌋ of the run's stream
// (purpose kStep0), so one block and two Box–Muller pairs serve 4/N steps. Each lane caches its
// current block; at a step the lanes that start a new block are compacted (no branches), their
// blocks drawn in one vectorisable pass, and every lane's normals picked from its cache by selects.
// The numbers depend only on (seed, stream, step), never on the lane or the batch.
#include <Eigen/Core>
#include <cstdint>

#include "engine/rng.hpp"

namespace hmco {

// A scenario keeps them in its per-lane state (engine/scenarios/lane_state.hpp).
struct NormalCacheArrays {
  int lanes = 0;                    // stride of the (4 × lanes) arrays
  double* cache = nullptr;          // element e of lane l's current block at e·lanes + l
  int* refill_lane = nullptr;       // scratch (lanes)
  std::uint64_t* refill_stream = nullptr;  // scratch (lanes)
  std::uint64_t* refill_block = nullptr;   // scratch (lanes)
  double* refill_normals = nullptr;        // scratch (4 × lanes)
};

namespace amortized_detail {

template <bool kWide>
[[gnu::always_inline]] inline void draw_blocks(int count, std::uint64_t seed, const std::uint64_t* __restrict stream,
                                               const std::uint64_t* __restrict block, double* __restrict n0,
                                               double* __restrict n1, double* __restrict n2, double* __restrict n3) {
  for (int t = 0; t < count; ++t) {
    const auto w = draw_block_for<kWide>(seed, stream[t], block[t], DrawPurpose::kStep0);
    box_muller(w[0], w[1], &n0[t], &n1[t]);
    box_muller(w[2], w[3], &n2[t], &n3[t]);
  }
}

[[gnu::always_inline]] inline void pick(int begin, int end, std::uint64_t offset, std::uint64_t n,
                                        const std::uint64_t* __restrict position, const double* __restrict c0,
                                        const double* __restrict c1, const double* __restrict c2,
                                        const double* __restrict c3, double* __restrict out) {
  for (int lane = begin; lane < end; ++lane) {
    const double e = small_uint_to_double((position[lane] * n + offset) & 3);
    out[lane] = e == 0.0 ? c0[lane] : e == 1.0 ? c1[lane] : e == 2.0 ? c2[lane] : c3[lane];
  }
}

}  // namespace amortized_detail

// This step's N normals for lanes [begin, end): normal i into out + i·out_stride. N ∈ {1, 2, 4}.
// kWide: Philox on 64-bit words (rng.hpp; the AVX-512 level).
template <bool kWide>
[[gnu::always_inline]] inline void draw_amortized_normals(const NormalCacheArrays& c, int normals_per_step,
                                                          std::uint64_t seed, const std::uint64_t* stream,
                                                          const std::uint64_t* position, int begin, int end,
                                                          double* out, int out_stride) {
  const std::uint64_t n = static_cast<std::uint64_t>(normals_per_step);
  int count = 0;  // lanes whose step starts a new block, compacted without branches
  for (int lane = begin; lane < end; ++lane) {
    c.refill_lane[count] = lane;
    count += ((position[lane] * n) & 3) == 0;
  }
  for (int t = 0; t < count; ++t) {
    const int lane = c.refill_lane[t];
    c.refill_stream[t] = stream[lane];
    c.refill_block[t] = position[lane] * n / 4;
  }
  double* fresh = c.refill_normals;
  amortized_detail::draw_blocks<kWide>(count, seed, c.refill_stream, c.refill_block, fresh, fresh + c.lanes,
                                fresh + 2 * c.lanes, fresh + 3 * c.lanes);
  for (int t = 0; t < count; ++t)
    for (int e = 0; e < 4; ++e) c.cache[e * c.lanes + c.refill_lane[t]] = fresh[e * c.lanes + t];
  for (int i = 0; i < normals_per_step; ++i)
    amortized_detail::pick(begin, end, static_cast<std::uint64_t>(i), n, position, c.cache, c.cache + c.lanes,
                           c.cache + 2 * c.lanes, c.cache + 3 * c.lanes, out + static_cast<std::ptrdiff_t>(i) * out_stride);
}

}  // namespace hmco
