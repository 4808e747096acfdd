#pragma once
// Sobol' points in [0, 1)^d with the Joe–Kuo direction numbers (design_joe_kuo.hpp), 30 bits per
// coordinate and Gray-code order: unscrambled, point i is exactly row i of
// scipy.stats.qmc.Sobol(d, scramble=False).random(n) (point 0 is the origin). Scrambled: each
// dimension's generator matrix is multiplied by a random lower-triangular binary matrix with unit
// diagonal and the digits get a random digital shift (Matoušek's linear matrix scramble + digital
// shift, as scipy's scramble=True does, but with the Philox draws of design_draws.hpp, so the
// points differ from scipy's), a pure function of (d, n, seed).
#include <cstdint>
#include <vector>

namespace hmco::config {

inline constexpr int kSobolBits = 30;

// n × d, row-major. d in [1, kSobolDims], n in [0, 2^kSobolBits] (std::invalid_argument otherwise).
std::vector<double> sobol_points(int d, std::int64_t n, bool scramble, std::uint64_t seed);

}  // namespace hmco::config
