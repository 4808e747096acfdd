// Random and Latin-hypercube points from the design's Philox draws (design_draws.hpp).
#include <algorithm>
#include <numeric>

#include "studies/config/design_draws.hpp"
#include "studies/config/design_points.hpp"

namespace hmco::config {

std::vector<double> random_points(int d, std::int64_t n, std::uint64_t seed) {
  std::vector<double> out(static_cast<std::size_t>(n * d));
  for (std::int64_t i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) {
      const Philox4x32Block b = design_block(seed, DesignDraw::kRandom, static_cast<std::uint32_t>(j),
                                             static_cast<std::uint64_t>(i));
      out[static_cast<std::size_t>(i * d + j)] = unit_from(b[0], b[1]);
    }
  return out;
}

// Factor j's stratum of point i is the rank of its 64-bit key among the N keys (ties, of
// probability < N²/2⁶⁵, by point index): a uniform random permutation.
std::vector<double> lhs_points(int d, std::int64_t n, std::uint64_t seed) {
  std::vector<double> out(static_cast<std::size_t>(n * d));
  std::vector<std::uint64_t> keys(static_cast<std::size_t>(n));
  std::vector<double> jitter(static_cast<std::size_t>(n));
  std::vector<std::int64_t> order(static_cast<std::size_t>(n));
  for (int j = 0; j < d; ++j) {
    for (std::int64_t i = 0; i < n; ++i) {
      const Philox4x32Block b =
          design_block(seed, DesignDraw::kLhs, static_cast<std::uint32_t>(j), static_cast<std::uint64_t>(i));
      keys[static_cast<std::size_t>(i)] = key_from(b[0], b[1]);
      jitter[static_cast<std::size_t>(i)] = unit_from(b[2], b[3]);
    }
    std::iota(order.begin(), order.end(), std::int64_t{0});
    std::sort(order.begin(), order.end(), [&](std::int64_t a, std::int64_t b) {
      const std::uint64_t ka = keys[static_cast<std::size_t>(a)], kb = keys[static_cast<std::size_t>(b)];
      return ka != kb ? ka < kb : a < b;
    });
    for (std::int64_t rank = 0; rank < n; ++rank) {
      const std::int64_t i = order[static_cast<std::size_t>(rank)];
      const double u = (static_cast<double>(rank) + jitter[static_cast<std::size_t>(i)]) / static_cast<double>(n);
      out[static_cast<std::size_t>(i * d + j)] = std::min(u, 1.0 - 0x1p-53);  // [0, 1) after rounding too
    }
  }
  return out;
}

}  // namespace hmco::config
