#pragma once
// The random numbers of a study design (scrambling, LHS, random, Morris): Philox4x32-10
// (engine/rng.hpp) keyed by design.seed, purpose kDesign, so they never reuse a run's numbers.
// The counter is (position, stream = use·2³² + index): a number depends only on the seed, what it
// is for, the factor (or dimension) and the point, never on how many points are asked for.
#include <cstdint>

#include "engine/rng.hpp"

namespace hmco::config {

enum class DesignDraw : std::uint32_t {
  kRandom = 0,       // index = factor, position = point: 53-bit uniform (words 0, 1)
  kLhs = 1,          // index = factor, position = point: order key (words 0, 1), jitter (words 2, 3)
  kScrambleRow = 2,  // index = dimension, position = row of its lower-triangular scrambling matrix
  kShift = 3,        // index = dimension, position 0: its digital shift
  kMorris = 4,       // index = factor, position = trajectory: level, direction, order key
};

inline Philox4x32Block design_block(std::uint64_t seed, DesignDraw use, std::uint32_t index, std::uint64_t position) {
  const std::uint64_t stream = (static_cast<std::uint64_t>(use) << 32) | index;
  return draw_block(seed, stream, position, DrawPurpose::kDesign);
}

// [0, 1) with 53 random bits from two words.
inline double unit_from(std::uint32_t hi, std::uint32_t lo) {
  const std::uint64_t bits = (static_cast<std::uint64_t>(hi) << 21) ^ (static_cast<std::uint64_t>(lo) >> 11);
  return static_cast<double>(bits & ((std::uint64_t{1} << 53) - 1)) * 0x1p-53;
}

inline std::uint64_t key_from(std::uint32_t hi, std::uint32_t lo) {
  return (static_cast<std::uint64_t>(hi) << 32) | lo;
}

// An integer in [0, n) by Lemire's multiply-shift: bias below n / 2³², negligible for the counts here
// (levels, factors).
inline std::uint32_t below(std::uint32_t word, std::uint32_t n) {
  return static_cast<std::uint32_t>((static_cast<std::uint64_t>(word) * n) >> 32);
}

}  // namespace hmco::config
