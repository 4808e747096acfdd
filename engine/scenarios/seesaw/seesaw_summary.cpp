// The seesaw's summary (analysis/summary/scenario_summary.hpp): its optimum, critical damping.
// Definitions — analysis/python/hmco/scenarios/seesaw.py implements exactly these, with the same
// floating-point operations (tests/python/test_stats_agree.py):
// - Seesaw: K_p = k_ph + Σ_agents k_p, K_d = k_dh + Σ_agents k_d (learned gains at θ_final, the
//   others at their fixed config values), summed human first, then agents in file order. The learned
//   k_d's target is k_d* = 2√(max(K_p, 0) J) − (K_d − learned k_d) (= 2√((k_ph + k_pm) J) − k_dh
//   for one machine learning k_d; optimum_value, from the config). If some agent learns k_p (the
//   duo), K_p varies per run and the error is the run's distance along k_d to the critical manifold
//   K_d = 2√(K_p J) (optimum_value NaN). Error = learned k_d − k_d*; within = |error| ≤
//   gain_tolerance_rel · |k_d*|.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "analysis/summary/scenario_summary.hpp"

namespace hmco::summary {
namespace {

// Agents that learn k_d: the distance to critical damping, k_d* from the cell's config (K_p fixed)
// or per run (some agent learns k_p: the critical manifold).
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

OptimumError optimum(const SummaryCell& s) {
  const bool learns_kd = std::any_of(s.info.begin(), s.info.end(), [](const ParamInfo& p) { return p.gain == "kd"; });
  if (!learns_kd) return no_optimum();
  return critical_damping_error(s.file, s.info, s.kept, s.config, s.cell, s.options.gain_tolerance_rel);
}

}  // namespace

ScenarioSummary seesaw_summary() { return {.name = "seesaw", .optimum = &optimum}; }

}  // namespace hmco::summary
