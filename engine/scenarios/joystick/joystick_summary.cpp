// The joystick's summary (analysis/summary/scenario_summary.hpp): its angles and its optimum, the
// twist. Definitions — analysis/python/hmco/scenarios/joystick.py implements exactly these, with the
// same floating-point operations (tests/python/test_stats_agree.py):
// - Units: its parameters in "rad" are angles, shown in degrees, x_deg = x_rad · (180/π).
// - Joystick with a uniform twist field: β [deg] per cell from the sweep axis `scenario.twist_deg`
//   if swept, else the config's scenario.twist_deg. A task that changes (scenario.twist_change_*,
//   engine/MODEL.md §6.5): each run against the β in force after its last update, and the β column
//   shows β after the whole change. An adapting joystick human (§6.4) holds x_final of the
//   compensation: d = θ_final,deg + x_final,deg − β. For each angle d = θ_final,deg − β [deg]:
//   winding k = ⌈(d − 180)/360⌉ and wrapped error wrap = d − 360 k ∈ (−180°, 180°] — §6.1's
//   k = round(d/360) with half turns rounded toward −∞ (d = 180 → k = 0; d = −180 → k = −1;
//   d = 540 → k = 1), the one rounding for which d = wrap + 360 k with wrap in that interval. With
//   several angle parameters (rbf), a run's error and winding number are those of its parameter with
//   the largest |wrap| (the first of equals), and it is within when every parameter is within
//   angle_tolerance_deg (|wrap| ≤ band).
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "analysis/summary/scenario_summary.hpp"
#include "engine/scenarios/joystick/twist_schedule.hpp"

namespace hmco::summary {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// |d| the winding number is computed for (k fits an int64 exactly).
constexpr double kMaxWindableDeg = 1e15;

// The task change of a cell (engine/MODEL.md §6.5): β shifts by delta_deg from update `update` on,
// over `span` updates. A run is judged against the β in force after its last update.
struct TwistChange {
  double delta_deg = 0.0;
  long long update = 1, span = 1;
  double beta_after(double beta_deg, long long updates) const;  // β [deg] after `updates` updates
};

// With a uniform twist β [deg] (shifted per run by `change`): per run the angle parameter with the
// largest |wrap| of θ + x − β, x the adapting human's final compensation (0 for a fixed human).
// `value` is β after the whole change.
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

OptimumError optimum(const SummaryCell& s) {
  bool any_angle = false;
  for (const ParamInfo& p : s.info) any_angle = any_angle || p.angle;
  if (!any_angle || s.config.text(s.cell, "scenario.twist_field").value_or("uniform") != "uniform") return no_optimum();
  const std::optional<double> beta = s.config.number(s.cell, "scenario.twist_deg");
  if (!beta) return no_optimum();
  TwistChange change;  // engine/MODEL.md §6.5; absent keys: a stationary task
  change.delta_deg = s.config.number_or(s.cell, "scenario.twist_change_deg", 0.0);
  change.update = static_cast<long long>(s.config.number_or(s.cell, "scenario.twist_change_update", 1.0));
  change.span = static_cast<long long>(s.config.number_or(s.cell, "scenario.twist_change_span", 1.0));
  return twist_error(s.file, s.info, s.kept, *beta, s.options.angle_tolerance_deg, change);
}

}  // namespace

ScenarioSummary joystick_summary() { return {.name = "joystick", .angles = true, .optimum = &optimum}; }

}  // namespace hmco::summary
