#include "analysis/summary/settle_time.hpp"

#include <algorithm>
#include <cmath>

namespace hmco::summary {

namespace {

// Settle update u* of one run: rows 0..n_updates, tolerance tol[h] per parameter.
std::int64_t settle_update(const results::ResultFile& f, std::int64_t run, const std::vector<double>& tol) {
  const std::int64_t last = f.n_updates[static_cast<std::size_t>(run)];
  for (std::int64_t u = last; u >= 0; --u) {
    for (std::int64_t h = 0; h < f.params; ++h) {
      const double dev = std::fabs(f.theta_at(run, u, h) - final_theta(f, run, h));
      if (!(dev <= tol[static_cast<std::size_t>(h)])) return u + 1;  // NaN counts as "outside"
    }
  }
  return 0;
}

std::int64_t episodes_until(const results::ResultFile& f, std::int64_t run, std::int64_t settle) {
  std::int64_t sum = 0;
  for (std::int64_t u = 1; u <= settle; ++u) sum += std::max(0, f.n_loop_episodes[f.trace_index(run, u)]);
  return sum;
}

}  // namespace

SettleTimes settle_times(const results::ResultFile& f, const std::vector<ParamInfo>& info,
                         const std::vector<std::int64_t>& kept, const SummaryOptions& o) {
  SettleTimes t;
  std::vector<double> tol(static_cast<std::size_t>(f.params));
  for (std::int64_t r : kept) {
    for (std::int64_t h = 0; h < f.params; ++h)
      tol[static_cast<std::size_t>(h)] = info[static_cast<std::size_t>(h)].angle
                                             ? o.settle_angle_tol_deg / kDegPerRad
                                             : o.settle_gain_rel * std::fabs(final_theta(f, r, h)) + o.settle_gain_abs;
    const std::int64_t u = settle_update(f, r, tol);
    t.updates.push_back(static_cast<double>(u));
    t.episodes.push_back(static_cast<double>(episodes_until(f, r, u)));
  }
  return t;
}

}  // namespace hmco::summary
