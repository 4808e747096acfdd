#pragma once
// Philox4x32-10 blocks of many lanes at once, on GCC vector types with each ISA level's pmuludq:
// words 0 and 1 of block (seed, stream[i], position[i], purpose) for lanes i in [0, n), as doubles (the exact
// integers 0 … 2³² − 1, what small_uint_to_double gives). The same words as draw_block bit for bit
// (tests/engine/test_rng.cpp), at a fraction of the instructions the vectoriser makes of the
// scalar form: per round and vector two widening products (pmuludq reads only the low 32 bits of
// each 64-bit element, so no word is masked or repacked between rounds), two shifts and four xors.
// Each function does the lanes that fill whole vectors and returns how many; the caller draws the
// rest with draw_block.
#include <immintrin.h>

#include <cstdint>

#include "engine/rng.hpp"

namespace hmco {
namespace philox_lanes_detail {

constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u, kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;
// 2⁵² as a double's bits: OR-ing a 32-bit word into its mantissa and subtracting 2⁵² gives the word exactly.
constexpr std::uint64_t kTwo52Bits = 0x4330000000000000ULL;

// The ten round keys (key + r·W mod 2³², each half).
struct RoundKeys {
  std::uint32_t k0[10], k1[10];
  explicit RoundKeys(std::uint64_t seed) {
    std::uint32_t a = static_cast<std::uint32_t>(seed), b = static_cast<std::uint32_t>(seed >> 32);
    for (int r = 0; r < 10; ++r, a += kW0, b += kW1) {
      k0[r] = a;
      k1[r] = b;
    }
  }
};

template <int kBytes>
using U64Vec [[gnu::vector_size(kBytes)]] = std::uint64_t;
template <int kBytes>
using F64Vec [[gnu::vector_size(kBytes)]] = double;

}  // namespace philox_lanes_detail

// One body for the three levels: V the vector of 64-bit words (GCC's vector extension: the shifts,
// xors and masks are plain operators), MUL the level's pmuludq.
#define HMCO_PHILOX_LANES_BODY(BYTES, MUL)                                                                     \
  using V = philox_lanes_detail::U64Vec<BYTES>;                                                                \
  using D = philox_lanes_detail::F64Vec<BYTES>;                                                                \
  constexpr int kWidth = (BYTES) / 8;                                                                          \
  const philox_lanes_detail::RoundKeys keys(seed);                                                             \
  V k0[10], k1[10];                                                                                            \
  for (int r = 0; r < 10; ++r) {                                                                               \
    k0[r] = V{} + keys.k0[r];                                                                                  \
    k1[r] = V{} + keys.k1[r];                                                                                  \
  }                                                                                                            \
  const V m0 = V{} + philox_lanes_detail::kM0, m1 = V{} + philox_lanes_detail::kM1;                            \
  const std::uint64_t purpose_bits = static_cast<std::uint32_t>(purpose);                                      \
  int i = 0;                                                                                                   \
  for (; i + kWidth <= n; i += kWidth) {                                                                       \
    V pos, str;                                                                                                \
    __builtin_memcpy(&pos, position + i, sizeof pos);                                                          \
    __builtin_memcpy(&str, stream + i, sizeof str);                                                            \
    /* draw_block's counter; words 0 and 2 keep high bits that only the products see, and ignore */           \
    V c0 = pos, c1 = pos >> 32, c2 = str, c3 = purpose_bits | (((str >> 32) << 8) & 0xFFFFFFFFu);              \
    _Pragma("GCC unroll 10") for (int r = 0; r < 10; ++r) {                                                    \
      const V p0 = MUL(c0, m0), p1 = MUL(c2, m1);                                                              \
      c0 = (p1 >> 32) ^ c1 ^ k0[r];                                                                            \
      c2 = (p0 >> 32) ^ c3 ^ k1[r];                                                                            \
      c1 = p1; /* the product's low word; its high half only reaches the next xor into c0 or c2 */            \
      c3 = p0;                                                                                                 \
    }                                                                                                          \
    const D w0 = reinterpret_cast<D>((c0 & 0xFFFFFFFFu) | philox_lanes_detail::kTwo52Bits) - 0x1p52;          \
    const D w1 = reinterpret_cast<D>((c1 & 0xFFFFFFFFu) | philox_lanes_detail::kTwo52Bits) - 0x1p52;          \
    __builtin_memcpy(word0 + i, &w0, sizeof w0);                                                               \
    __builtin_memcpy(word1 + i, &w1, sizeof w1);                                                               \
  }                                                                                                            \
  return i;

// Baseline x86-64 (SSE2): two lanes per vector.
inline int philox_words01_sse2(int n, std::uint64_t seed, const std::uint64_t* stream, const std::uint64_t* position,
                               DrawPurpose purpose, double* word0, double* word1) {
#define HMCO_MUL(a, b) reinterpret_cast<V>(_mm_mul_epu32(reinterpret_cast<__m128i>(a), reinterpret_cast<__m128i>(b)))
  HMCO_PHILOX_LANES_BODY(16, HMCO_MUL)
#undef HMCO_MUL
}

[[gnu::target("avx2")]] inline int philox_words01_avx2(int n, std::uint64_t seed, const std::uint64_t* stream,
                                                        const std::uint64_t* position, DrawPurpose purpose,
                                                        double* word0, double* word1) {
#define HMCO_MUL(a, b) reinterpret_cast<V>(_mm256_mul_epu32(reinterpret_cast<__m256i>(a), reinterpret_cast<__m256i>(b)))
  HMCO_PHILOX_LANES_BODY(32, HMCO_MUL)
#undef HMCO_MUL
}

// The masked form with every lane on: GCC 12's unmasked one reads an undefined vector and warns.
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] inline int philox_words01_avx512(
    int n, std::uint64_t seed, const std::uint64_t* stream, const std::uint64_t* position, DrawPurpose purpose,
    double* word0, double* word1) {
#define HMCO_MUL(a, b) \
  reinterpret_cast<V>(_mm512_maskz_mul_epu32(0xFF, reinterpret_cast<__m512i>(a), reinterpret_cast<__m512i>(b)))
  HMCO_PHILOX_LANES_BODY(64, HMCO_MUL)
#undef HMCO_MUL
}

#undef HMCO_PHILOX_LANES_BODY

}  // namespace hmco
