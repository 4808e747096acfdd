#include "studies/config/design_sobol.hpp"

#include <array>
#include <bit>
#include <stdexcept>
#include <string>

#include "studies/config/design_draws.hpp"
#include "studies/config/design_joe_kuo.hpp"

namespace hmco::config {
namespace {

using Directions = std::array<std::uint32_t, kSobolBits>;  // V_k = m_k · 2^(bits − k), k = 1 … bits

// Bratley & Fox (ACM TOMS 659) / Joe & Kuo's recurrence, on the scaled direction numbers:
// V_k = V_{k−s} ⊕ (V_{k−s} >> s) ⊕ a_1 V_{k−1} ⊕ … ⊕ a_{s−1} V_{k−s+1}.
Directions directions(int dim) {
  Directions v{};
  if (dim == 0) {  // van der Corput: every m_k = 1
    for (int k = 0; k < kSobolBits; ++k) v[k] = std::uint32_t{1} << (kSobolBits - 1 - k);
    return v;
  }
  const JoeKuoLine& line = kJoeKuo[static_cast<std::size_t>(dim - 1)];
  const int s = line.s;
  for (int k = 0; k < s && k < kSobolBits; ++k) v[k] = line.m[k] << (kSobolBits - 1 - k);
  for (int k = s; k < kSobolBits; ++k) {
    std::uint32_t x = v[k - s] ^ (v[k - s] >> s);
    for (int i = 1; i < s; ++i)
      if ((line.a >> (s - 1 - i)) & 1u) x ^= v[k - i];
    v[k] = x;
  }
  return v;
}

// Left-multiplies the generator matrix (columns V_k, digit 1 = the top bit) by a random
// lower-triangular matrix L with unit diagonal: digit r of the new column is the parity of
// (row r of L) & V_k, row r having its own digit and random bits for the digits above it.
void scramble_matrix(Directions& v, std::uint64_t seed, std::uint32_t dim) {
  std::array<std::uint32_t, kSobolBits> rows{};
  for (int r = 0; r < kSobolBits; ++r) {
    const std::uint32_t own = std::uint32_t{1} << (kSobolBits - 1 - r);
    const std::uint32_t above = ~((own << 1) - 1) & ((std::uint32_t{1} << kSobolBits) - 1);
    rows[r] = own | (design_block(seed, DesignDraw::kScrambleRow, dim, static_cast<std::uint64_t>(r))[0] & above);
  }
  for (std::uint32_t& col : v) {
    std::uint32_t out = 0;
    for (int r = 0; r < kSobolBits; ++r)
      if (std::popcount(rows[r] & col) & 1) out |= std::uint32_t{1} << (kSobolBits - 1 - r);
    col = out;
  }
}

}  // namespace

std::vector<double> sobol_points(int d, std::int64_t n, bool scramble, std::uint64_t seed) {
  if (d < 1 || d > kSobolDims)
    throw std::invalid_argument("sobol_points: d = " + std::to_string(d) + ", allowed [1, " +
                                std::to_string(kSobolDims) + "]");
  if (n < 0 || n > (std::int64_t{1} << kSobolBits))
    throw std::invalid_argument("sobol_points: n = " + std::to_string(n) + ", allowed [0, 2^30]");
  std::vector<Directions> v(static_cast<std::size_t>(d));
  std::vector<std::uint32_t> x(static_cast<std::size_t>(d), 0);
  for (int j = 0; j < d; ++j) {
    v[j] = directions(j);
    if (scramble) {
      scramble_matrix(v[j], seed, static_cast<std::uint32_t>(j));
      x[j] = design_block(seed, DesignDraw::kShift, static_cast<std::uint32_t>(j), 0)[0] &
             ((std::uint32_t{1} << kSobolBits) - 1);
    }
  }
  std::vector<double> out(static_cast<std::size_t>(n * d));
  constexpr double kScale = 0x1p-30;
  for (std::int64_t i = 0; i < n; ++i) {
    if (i > 0) {  // Gray-code order: point i differs from point i − 1 by V at the lowest set bit of i
      const int c = std::countr_zero(static_cast<std::uint64_t>(i));
      for (int j = 0; j < d; ++j) x[j] ^= v[j][c];
    }
    for (int j = 0; j < d; ++j) out[static_cast<std::size_t>(i * d + j)] = x[j] * kScale;
  }
  return out;
}

}  // namespace hmco::config
