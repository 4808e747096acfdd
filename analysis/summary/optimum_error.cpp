#include "analysis/summary/optimum_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "engine/scenarios/joystick/twist_schedule.hpp"

namespace hmco::summary {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// |d| the winding number is computed for (k fits an int64 exactly).
constexpr double kMaxWindableDeg = 1e15;
}  // namespace

OptimumError no_optimum() {
  OptimumError e;
  e.value = kNaN;
  e.tolerance = kNaN;
  return e;
}

// d − 180 is exact near the boundary (Sterbenz), so d = 180 gives k = 0 and the next double above it
// k = 1; hmco.stats.wind_deg is the same expression.
std::pair<std::int64_t, double> wind(double d_deg) {
  const double k = std::ceil((d_deg - 180.0) / 360.0);
  return {static_cast<std::int64_t>(k), d_deg - 360.0 * k};
}

double TwistChange::beta_after(double beta_deg, long long updates) const {
  if (delta_deg == 0.0) return beta_deg;
  return beta_deg + delta_deg * twist_change_fraction(updates, update, span);
}

OptimumError twist_error(const results::ResultFile& f, const std::vector<ParamInfo>& info,
                         const std::vector<std::int64_t>& kept, double beta_deg, double tolerance_deg,
                         const TwistChange& change) {
  OptimumError e = no_optimum();
  e.optimum = Optimum::kTwist;
  e.value = change.beta_after(beta_deg, twist_settled_update(change.update, change.span));
  e.tolerance = tolerance_deg;
  for (std::int64_t r : kept) {
    double beta_run = change.beta_after(beta_deg, f.n_updates[static_cast<std::size_t>(r)]);
    // An adapting human holds x of the compensation (engine/MODEL.md §6.4): θ's optimum is β − x.
    const std::size_t ri = static_cast<std::size_t>(r);
    if (const std::vector<double>* x = f.output("human_x_final"); x && ri < x->size() && std::isfinite((*x)[ri]))
      beta_run -= (*x)[ri] * kDegPerRad;
    double worst = -1, worst_wrap = kNaN;
    std::int64_t worst_k = 0;
    bool finite = true;
    for (std::int64_t h = 0; h < f.params; ++h) {
      if (!info[static_cast<std::size_t>(h)].angle) continue;
      const double d = final_theta(f, r, h) * kDegPerRad - beta_run;
      // β comes from the file (a sweep axis or config_toml): beyond ±1e15° a winding number is
      // meaningless (and would not fit an integer), so such a run is not judged.
      if (!std::isfinite(d) || std::fabs(d) > kMaxWindableDeg) {
        finite = false;
        continue;
      }
      const auto [k, w] = wind(d);
      if (std::fabs(w) > worst) worst = std::fabs(w), worst_wrap = w, worst_k = k;
    }
    if (!finite) continue;  // θ_final is finite (the reader checks it); β may not be
    e.errors.push_back(worst_wrap);
    ++e.judged;
    if (worst <= tolerance_deg) ++e.hits;
    if (worst_k == 0) ++e.winding_zero;
    else if (worst_k == 1) ++e.winding_plus_one;
    else if (worst_k == -1) ++e.winding_minus_one;
    else ++e.winding_other;
  }
  return e;
}

OptimumError critical_damping_error(const results::ResultFile& f, const std::vector<ParamInfo>& info,
                                    const std::vector<std::int64_t>& kept, const CellConfig& config,
                                    std::int32_t c, double tolerance_rel) {
  const bool learns_kp = std::any_of(info.begin(), info.end(), [](const ParamInfo& p) { return p.gain == "kp"; });
  OptimumError e = no_optimum();
  e.optimum = learns_kp ? Optimum::kCriticalManifold : Optimum::kCriticalDamping;
  e.tolerance = tolerance_rel;
  const double inertia = config.number_or(c, "scenario.inertia", 1.0);
  const double human_kp = config.number_or(c, "scenario.human_kp", 0.0);
  const double human_kd = config.number_or(c, "scenario.human_kd", 0.0);
  // K_p and the k_d that is not learned, summed human first, then agents in file order.
  for (std::int64_t r : kept) {
    double kp = human_kp, kd_other = human_kd, kd_learned = 0;
    for (const std::string& agent : f.agent_names) {
      for (const char* gain : {"kp", "kd"}) {
        std::optional<double> learned;
        for (std::int64_t h = 0; h < f.params; ++h)
          if (info[static_cast<std::size_t>(h)].agent == agent && info[static_cast<std::size_t>(h)].gain == gain)
            learned = final_theta(f, r, h);
        const double fixed = config.number_or(c, "agents." + agent + ".init." + gain, 0.0);
        if (std::string(gain) == "kp") kp += learned.value_or(fixed);
        else if (learned) kd_learned += *learned;
        else kd_other += fixed;
      }
    }
    const double target = 2.0 * std::sqrt(std::max(0.0, kp) * inertia) - kd_other;
    const double err = kd_learned - target;
    if (!std::isfinite(err)) continue;  // not possible for a finished run (finite θ_final)
    e.errors.push_back(err);
    ++e.judged;
    if (std::fabs(err) <= tolerance_rel * std::fabs(target)) ++e.hits;
  }
  if (e.optimum == Optimum::kCriticalDamping) {
    // K_p is fixed: k_d* from the config, in the per-run sums' order (so it equals their target).
    double kp = human_kp, kd_other = human_kd;
    for (const std::string& agent : f.agent_names) {
      kp += config.number_or(c, "agents." + agent + ".init.kp", 0.0);
      const bool learns = std::any_of(info.begin(), info.end(),
                                      [&](const ParamInfo& p) { return p.agent == agent && p.gain == "kd"; });
      if (!learns) kd_other += config.number_or(c, "agents." + agent + ".init.kd", 0.0);
    }
    e.value = 2.0 * std::sqrt(std::max(0.0, kp) * inertia) - kd_other;
  }
  return e;
}

}  // namespace hmco::summary
