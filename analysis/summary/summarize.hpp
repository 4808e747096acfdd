#pragma once
// `hmco summarize OUT.h5 [--csv FILE]`: one row per cell of a result file — sweep values, run
// counts by status, θ_final location and spread, the error against the analytic optimum where one
// is known, and the learning time (settle updates / episodes, SPEC §5a).
//
// Definitions (a Python implementation in analysis/python computes the same numbers):
// - Runs counted: every run of the cell. θ statistics, errors, shares and settle times use the
//   finished, non-diverged runs only (diverged runs are counted in `diverged`; pending runs are not
//   written yet), so no NaN reaches a statistic; a statistic without data is NaN, printed "n/a".
// - θ_final in display units: joystick angles (units "rad" in a joystick study) in degrees, every
//   other parameter in its stored unit. Quantiles: NumPy's default linear interpolation; the 95 % CI
//   is the Student-t interval for the mean (statistics.hpp).
// - Joystick with a uniform twist field: β per cell from the sweep axis `scenario.twist_deg` if
//   swept, else the config's scenario.twist_deg. For each angle d = θ_final − β [deg]:
//   winding k = ceil(d/360 − 1/2) (= round(d/360), halves toward −∞) and the wrapped error
//   wrap(d) = d − 360 k ∈ (−180°, 180°]. With several angle parameters (rbf), a run's error and
//   winding number are those of its parameter with the largest |wrap|, and it is "within" when every
//   parameter is within angle_tolerance_deg.
// - Seesaw: K_p = k_ph + Σ_agents k_p, K_d = k_dh + Σ_agents k_d (learned gains at θ_final, the
//   others at their fixed config values). The learned k_d's target is the critical damping
//   k_d* = 2√(K_p J) − (K_d − learned k_d) (= 2√((k_ph + k_pm) J) − k_dh for one machine learning
//   k_d). If some agent learns k_p (the duo), K_p varies per run and the error is the run's
//   distance along k_d to the critical manifold K_d = 2√(K_p J). Error = learned k_d − k_d*;
//   "within" = |error| ≤ gain_tolerance_rel · |k_d*|.
// - Settle (SPEC §5a): per run, u* = the first update u such that for every u' in u..n_updates,
//   max_h |θ[u', h] − θ_final[h]| ≤ tol_h, with tol_h = settle_angle_tol_deg (in rad) for joystick
//   angles and settle_gain_rel·|θ_final,h| + settle_gain_abs for every other parameter;
//   settle_episodes = Σ n_loop_episodes[1..u*] (0 when u* = 0). Reported as median and IQR.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/results/result_reader.hpp"
#include "analysis/summary/statistics.hpp"

namespace hmco::summary {

struct SummaryOptions {
  double confidence = 0.95;             // of every interval, (0, 1); issue 4: 95 %
  double angle_tolerance_deg = 2.0;     // joystick "within" band around β, > 0 [deg]; issue 4
  double gain_tolerance_rel = 0.10;     // seesaw "within" band, fraction of |k_d*|, > 0; issue 4
  double settle_angle_tol_deg = 2.0;    // settle tolerance of a joystick angle, > 0 [deg]; issue 4
  double settle_gain_rel = 0.05;        // settle tolerance of a gain: rel·|θ_final| + abs; issue 4
  double settle_gain_abs = 0.1;
};
// Throws std::invalid_argument naming the field, its value and the violated bound.
void validate(const SummaryOptions& options);

enum class Optimum {
  kNone,              // no analytic optimum known for this cell
  kTwist,             // joystick, uniform twist: θ* = β (+ 360° k)
  kCriticalDamping,   // seesaw, K_p fixed: k_d* constant per cell
  kCriticalManifold,  // seesaw, K_p learned: k_d* = 2√(K_p J) − … per run
};
const char* optimum_name(Optimum o);

struct ParamSummary {
  std::string name;                     // "agent.param", e.g. "machine.theta"
  std::string units;                    // display units ("deg" for joystick angles)
  bool angle = false;                   // a joystick angle, shown in degrees
  Location theta_final;                 // over finished, non-diverged runs [display units]
};

struct CellSummary {
  std::int32_t cell = 0;
  std::vector<std::string> axis_names;  // sweep-axis variables, the study's order
  std::vector<std::string> axis_values; // this cell's value on each, as text
  std::int64_t runs = 0;                // runs of the cell in the file
  std::int64_t converged = 0, max_updates = 0, budget = 0, diverged = 0, pending = 0;
  std::vector<ParamSummary> params;     // one per parameter, file order

  Optimum optimum = Optimum::kNone;
  double optimum_value = 0;             // β [deg] or k_d*; NaN when none or per-run (manifold)
  Location error;                       // wrapped error [deg] or k_d − k_d* (see the header comment)
  std::int64_t winding_zero = 0, winding_plus_one = 0, winding_minus_one = 0, winding_other = 0;
  double tolerance = 0;                 // the "within" band: degrees, or the relative gain band
  Share within;                         // share of runs within the band, Wilson CI

  Location settle_updates, settle_episodes;  // median and IQR are reported (SPEC §5a)
};

// One row per cell, cell order. Needs the traces (read_results with traces = true). Throws
// results::FormatError when the stored config TOML does not parse, std::invalid_argument for bad
// options.
std::vector<CellSummary> summarize(const hmco::results::ResultFile& file, const SummaryOptions& options = {});

// Aligned plain-text table for a terminal: a legend naming the definitions, then one row per cell.
// `title` (e.g. the study name, runs and file) is printed first when non-empty.
std::string format_table(const std::vector<CellSummary>& cells, const SummaryOptions& options = {},
                         const std::string& title = "");
// CSV with a header row, one row per cell, full precision; "n/a" where a statistic has no data.
std::string format_csv(const std::vector<CellSummary>& cells);

}  // namespace hmco::summary
