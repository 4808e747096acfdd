#include "analysis/sensitivity/morris.hpp"

#include <cmath>
#include <stdexcept>

namespace hmco::sensitivity {

double morris_delta(int levels) {
  if (levels < 2) throw std::invalid_argument("morris levels = " + std::to_string(levels) + ": need at least 2");
  return static_cast<double>(levels) / (2.0 * (levels - 1));
}

MorrisResult morris_indices(std::span<const double> y, int d, std::span<const MorrisStep> steps) {
  if (d < 1) throw std::invalid_argument("morris_indices: d = " + std::to_string(d) + " factors, need at least 1");
  const std::size_t width = static_cast<std::size_t>(d) + 1;
  if (y.size() % width != 0)
    throw std::invalid_argument("morris_indices: " + std::to_string(y.size()) + " values is not r (d + 1) with d = " +
                                std::to_string(d));
  const std::size_t r = y.size() / width;
  if (r < 2) throw std::invalid_argument("morris_indices: r = " + std::to_string(r) + " trajectories, need at least 2");
  if (steps.size() != r * static_cast<std::size_t>(d))
    throw std::invalid_argument("morris_indices: " + std::to_string(steps.size()) + " steps for " + std::to_string(r) +
                                " trajectories of " + std::to_string(d) + " factors, need r d");
  std::vector<std::vector<double>> effects(static_cast<std::size_t>(d));
  MorrisResult out;
  out.trajectories = static_cast<std::int64_t>(r);
  out.factors.assign(static_cast<std::size_t>(d), MorrisIndex{});
  for (std::size_t t = 0; t < r; ++t) {
    std::vector<bool> moved(static_cast<std::size_t>(d), false);
    for (std::size_t k = 0; k < static_cast<std::size_t>(d); ++k) {
      const MorrisStep& s = steps[t * static_cast<std::size_t>(d) + k];
      if (s.factor < 0 || s.factor >= d || !std::isfinite(s.delta) || s.delta == 0)
        throw std::invalid_argument("morris_indices: trajectory " + std::to_string(t) + ", step " + std::to_string(k) +
                                    ": factor " + std::to_string(s.factor) + " / delta " + std::to_string(s.delta) +
                                    " (a factor in [0, d) and a non-zero finite delta)");
      const std::size_t i = static_cast<std::size_t>(s.factor);
      if (moved[i])
        throw std::invalid_argument("morris_indices: trajectory " + std::to_string(t) + " moves factor " +
                                    std::to_string(i) + " twice; each trajectory moves every factor once");
      moved[i] = true;
      const double y0 = y[t * width + k], y1 = y[t * width + k + 1];
      if (std::isfinite(y0) && std::isfinite(y1)) effects[i].push_back((y1 - y0) / s.delta);
      else ++out.factors[i].dropped;
    }
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(d); ++i) {
    const std::vector<double>& e = effects[i];
    MorrisIndex& m = out.factors[i];
    m.effects = static_cast<std::int64_t>(e.size());
    if (e.empty()) continue;
    double sum = 0, abs_sum = 0;
    for (double x : e) sum += x, abs_sum += std::fabs(x);
    const double n = static_cast<double>(e.size());
    m.mu = sum / n;
    m.mu_star = abs_sum / n;
    if (e.size() < 2) continue;
    double ss = 0;
    for (double x : e) ss += (x - m.mu) * (x - m.mu);
    m.sigma = std::sqrt(ss / (n - 1));
  }
  return out;
}

}  // namespace hmco::sensitivity
