// Morris (1991) trajectories on a p-level grid, from the design's Philox draws (design_draws.hpp).
#include <algorithm>
#include <numeric>

#include "studies/config/design_draws.hpp"
#include "studies/config/design_points.hpp"

namespace hmco::config {

std::vector<double> morris_points(int d, std::int64_t trajectories, int levels, std::uint64_t seed) {
  const int p = levels;  // even (design_config.cpp): Δ is p/2 grid steps
  const double step = 1.0 / (p - 1);
  const int jump = p / 2;  // Δ = p / (2 (p − 1)) = jump · step
  std::vector<double> out(static_cast<std::size_t>(trajectories * (d + 1) * d));
  std::vector<int> level(static_cast<std::size_t>(d));
  std::vector<int> sign(static_cast<std::size_t>(d));
  std::vector<std::uint64_t> keys(static_cast<std::size_t>(d));
  std::vector<int> order(static_cast<std::size_t>(d));
  for (std::int64_t t = 0; t < trajectories; ++t) {
    for (int j = 0; j < d; ++j) {
      const Philox4x32Block b =
          design_block(seed, DesignDraw::kMorris, static_cast<std::uint32_t>(j), static_cast<std::uint64_t>(t));
      // The lower of the two levels the factor visits, uniform over those with +Δ inside the cube.
      const int low = static_cast<int>(below(b[0], static_cast<std::uint32_t>(p - jump)));
      sign[j] = (b[1] >> 31) ? -1 : 1;
      level[j] = sign[j] > 0 ? low : low + jump;
      keys[j] = key_from(b[2], b[3]);
    }
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return keys[a] != keys[b] ? keys[a] < keys[b] : a < b; });
    for (int m = 0; m <= d; ++m) {
      if (m > 0) level[order[m - 1]] += sign[order[m - 1]] * jump;
      double* row = out.data() + static_cast<std::size_t>((t * (d + 1) + m) * d);
      for (int j = 0; j < d; ++j) row[j] = level[j] * step;
    }
  }
  return out;
}

}  // namespace hmco::config
