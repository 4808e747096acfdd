#include <Random123/philox.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/isa.hpp"
#include "engine/philox_lanes.hpp"
#include "engine/rng.hpp"

namespace hmco {
namespace {

TEST(Philox, MatchesRandom123OnManyCounters) {
  r123::Philox4x32 reference;
  for (std::uint32_t i = 0; i < 1000; ++i) {
    const r123::Philox4x32::ctr_type c = {{i, i * 2654435761u, ~i, i ^ 0xdeadbeefu}};
    const r123::Philox4x32::key_type k = {{i * 40503u, 0x12345678u + i}};
    const auto want = reference(c, k);
    const Philox4x32Block got = philox4x32_10({c[0], c[1], c[2], c[3]}, {k[0], k[1]});
    for (int j = 0; j < 4; ++j) ASSERT_EQ(got[j], want[j]) << "counter " << i << " word " << j;
  }
}

// The 64-bit-word form gives the 32-bit form's words, for counters and keys over the whole range
// (the top bits of stream ids and seeds included), and draw_block_wide = draw_block.
TEST(Philox, WideWordsEqualTheThirtyTwoBitForm) {
  for (std::uint32_t i = 0; i < 5000; ++i) {
    const Philox4x32Block c = {i * 2654435761u, ~i, i ^ 0xdeadbeefu, 0xffffffffu - i * 7u};
    const std::array<std::uint32_t, 2> k = {i * 40503u, 0xfedcba98u + i};
    const Philox4x32Block want = philox4x32_10(c, k);
    const Philox4x32Wide got = philox4x32_10_wide({c[0], c[1], c[2], c[3]}, k[0], k[1]);
    for (int j = 0; j < 4; ++j) ASSERT_EQ(got[j], want[j]) << "counter " << i << " word " << j;
    const std::uint64_t seed = 0x9e3779b97f4a7c15ull * (i + 1), stream = 0xff00ff00ff00ffull * i + (1ull << 63) * (i & 1);
    const std::uint64_t position = 0x123456789abcull * i;
    for (DrawPurpose p : {DrawPurpose::kStep0, DrawPurpose::kStep1, DrawPurpose::kRunStart}) {
      const Philox4x32Block a = draw_block(seed, stream, position, p);
      const Philox4x32Wide b = draw_block_wide(seed, stream, position, p);
      for (int j = 0; j < 4; ++j) ASSERT_EQ(b[j], a[j]) << "draw " << i << " word " << j;
    }
  }
}

// The per-level lane functions give draw_block's words 0 and 1 as exact doubles, for every lane
// of whole vectors (and say so: the count returned), with seeds, stream ids and positions over
// the whole 64-bit range (their top bits included) and several purposes.
TEST(Philox, LaneFunctionsEqualDrawBlockAtEveryLevel) {
  const int n = 1003;  // not a multiple of any width: the count returned stops at the last whole vector
  std::vector<std::uint64_t> stream(n), position(n);
  for (int i = 0; i < n; ++i) {
    stream[i] = 0xff00ff00ff00ffull * i + (1ull << 63) * (i & 1) + (0xabull << 56) * (i % 3);
    position[i] = 0x123456789abcull * i + (i % 5 == 0 ? 0xffffffff00000000ull : 0) + (i % 7 == 0 ? 0xffffffffull : 0);
  }
  using LaneFunction = int (*)(int, std::uint64_t, const std::uint64_t*, const std::uint64_t*, DrawPurpose, double*,
                               double*);
  const struct {
    Isa isa;
    LaneFunction f;
    int width;
  } levels[] = {{Isa::kBaseline, philox_words01_sse2, 2}, {Isa::kAvx2, philox_words01_avx2, 4},
                {Isa::kAvx512, philox_words01_avx512, 8}};
  int tested = 0;
  for (const auto& level : levels) {
    if (!isa_supported(level.isa)) continue;
    ++tested;
    for (std::uint64_t seed : {0ull, 1ull, 0x9e3779b97f4a7c15ull, ~0ull}) {
      for (DrawPurpose p : {DrawPurpose::kStep0, DrawPurpose::kStep1, DrawPurpose::kHumanNoise, DrawPurpose::kDesign}) {
        std::vector<double> w0(n, -1.0), w1(n, -1.0);
        const int done = level.f(n, seed, stream.data(), position.data(), p, w0.data(), w1.data());
        ASSERT_EQ(done, n - n % level.width) << isa_name(level.isa);
        for (int i = 0; i < done; ++i) {
          const Philox4x32Block want = draw_block(seed, stream[i], position[i], p);
          ASSERT_EQ(w0[i], small_uint_to_double(want[0])) << isa_name(level.isa) << " lane " << i;
          ASSERT_EQ(w1[i], small_uint_to_double(want[1])) << isa_name(level.isa) << " lane " << i;
        }
        for (int i = done; i < n; ++i) ASSERT_EQ(w0[i], -1.0) << "lanes after the last whole vector are the caller's";
      }
    }
  }
  EXPECT_GE(tested, 1);
}

TEST(Philox, KnownAnswerOfTheRandom123Paper) {
  // Random123 kat_vectors: philox4x32 10 rounds, counter and key all zero.
  const Philox4x32Block got = philox4x32_10({0, 0, 0, 0}, {0, 0});
  EXPECT_EQ(got[0], 0x6627e8d5u);
  EXPECT_EQ(got[1], 0xe169c58du);
  EXPECT_EQ(got[2], 0xbc57ac4cu);
  EXPECT_EQ(got[3], 0x9b00dbd8u);
}

TEST(Philox, StreamsPositionsAndPurposesAreDistinct) {
  const auto a = draw_block(1, 0, 0, DrawPurpose::kStep0);
  EXPECT_NE(a, draw_block(2, 0, 0, DrawPurpose::kStep0));
  EXPECT_NE(a, draw_block(1, 1, 0, DrawPurpose::kStep0));
  EXPECT_NE(a, draw_block(1, 0, 1, DrawPurpose::kStep0));
  EXPECT_NE(a, draw_block(1, 0, 0, DrawPurpose::kStep1));
  EXPECT_NE(draw_block(1, 1ull << 32, 0, DrawPurpose::kStep0), a);
}

TEST(Uniform, OpenIntervalEndpoints) {
  EXPECT_GT(uniform_open(0u), 0.0);
  EXPECT_LT(uniform_open(0xffffffffu), 1.0);
  EXPECT_DOUBLE_EQ(uniform_open(0x80000000u), 0.5 + 0.5 * 0x1p-32);
}

TEST(BoxMuller, MomentsWithinStandardErrors) {
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0, cross = 0;
  for (int i = 0; i < n; ++i) {
    const auto w = draw_block(7, 3, i, DrawPurpose::kStep0);
    double a, b;
    box_muller(w[0], w[1], &a, &b);
    sum += a + b;
    sum2 += a * a + b * b;
    sum4 += a * a * a * a + b * b * b * b;
    cross += a * b;
  }
  const double m = 2.0 * n;
  EXPECT_NEAR(sum / m, 0.0, 4.0 / std::sqrt(m));               // sd of x = 1
  EXPECT_NEAR(sum2 / m, 1.0, 4.0 * std::sqrt(2.0 / m));        // sd of x² = √2
  EXPECT_NEAR(sum4 / m, 3.0, 4.0 * std::sqrt(96.0 / m));       // sd of x⁴ = √(105 − 9)
  EXPECT_NEAR(cross / n, 0.0, 4.0 / std::sqrt(double(n)));      // independent pair
}

}  // namespace
}  // namespace hmco
