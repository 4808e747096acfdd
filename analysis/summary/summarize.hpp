#pragma once
// `hmco summarize OUT.h5 [--csv FILE]`: one row per cell of a result file — sweep values, run
// counts by status, θ_final location and spread, the error against the analytic optimum where one
// is known, and the learning time (settle updates / episodes, engine/MODEL.md §5a).
//
// Definitions — analysis/python/hmco/cell_summary.py (`hmco.summary`) implements exactly these, with the same
// floating-point operations, and tests/python/test_stats_agree.py requires equal numbers on every
// golden file (engine/MODEL.md §5a; statistics.hpp for quantiles, means, t- and Wilson intervals):
// - Runs: run r belongs to cell r // replicates. `runs` counts every run of the cell, pending ones
//   included; converged … pending count its statuses. Every statistic — θ_final, the error, the
//   winding numbers, the share within the band and the settle times — is over the *kept* runs, the
//   finished runs that did not diverge (converged, max_updates, budget; engine/MODEL.md §5a): a
//   diverged run has no final policy (its trace stops at its last finite update, §5), so its θ is
//   no learning result. Diverged runs are counted in `diverged` only, so read a share together with
//   that count (within_n = converged + max_updates + budget). Pending runs enter nothing but the
//   counts. A statistic without data is NaN ("n/a").
// - Per scenario (analysis/summary/scenario_summary.hpp): the scenario named by the file's
//   scenario.kind may declare, in engine/scenarios/<name>/<name>_summary.cpp (its definitions are
//   written there), that its "rad" parameters are angles (shown in degrees, x_deg = x_rad · (180/π);
//   every other parameter in its stored unit) and an optimum with the error of each kept run
//   against it, the share within its band and (a twist) the winding numbers.
// - A scenario that declares no summary (a plugin's, or the bandit's; its file read without its
//   code): no optimum and no angles, and two statistics of its own outputs over the kept runs — the final return,
//   return_mean at the run's last update (row n_updates; a run without updates has none), and the
//   environment steps n_steps of the run (`generic`; hmco.summary's return_final, steps).
// - Settle (§5a): per kept run, u* = the first update u such that for every u' in u..n_updates
//   and every parameter h, |θ[u', h] − θ_final[h]| ≤ tol_h (a NaN counts as outside), with
//   tol_h = settle_angle_tol_deg / (180/π) [rad] for angles and
//   settle_gain_rel·|θ_final,h| + settle_gain_abs for every other parameter; settle_episodes =
//   Σ n_loop_episodes[1..u*] (0 when u* = 0). The reference is θ_final, not θ*: a learned gain
//   need not go to its optimum (§6.2), a duo has only a manifold; whether a run reached the
//   optimum is the separate "within" share. Reported as median and quartiles.
// - Bands: data/thesis_reference.toml is the one source of the angle band (`tol_deg` of its
//   angle claims, "§5a settle/reach tolerance"); kAngleToleranceDeg below and
//   hmco.stats.ANGLE_TOL_DEG repeat it because `hmco summarize` must work on a result file without
//   the repository, and the test checks the three agree. The gain bands have no claim in that file;
//   they are the constants below, equal to hmco.stats' GAIN_TOL_REL, SETTLE_GAIN_REL/_ABS (tested).
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/results/result_reader.hpp"
#include "analysis/summary/statistics.hpp"

namespace hmco::summary {

// The bands (header comment): the angle band is data/thesis_reference.toml's tol_deg.
inline constexpr double kAngleToleranceDeg = 2.0;   // "within" band of a twist and settle tolerance of an angle [deg]
inline constexpr double kGainToleranceRel = 0.10;   // "within" band of critical damping, fraction of |k_d*|
inline constexpr double kSettleGainRel = 0.05;      // settle tolerance of a gain: rel·|θ_final| + abs
inline constexpr double kSettleGainAbs = 0.1;

struct SummaryOptions {
  double confidence = 0.95;                          // of every interval, (0, 1)
  double angle_tolerance_deg = kAngleToleranceDeg;   // "within" band around a twist β, > 0 [deg]
  double gain_tolerance_rel = kGainToleranceRel;     // "within" band around k_d*, fraction of |k_d*|, > 0
  double settle_angle_tol_deg = kAngleToleranceDeg;  // settle tolerance of an angle, > 0 [deg]
  double settle_gain_rel = kSettleGainRel;           // settle tolerance of a gain: rel·|θ_final| + abs
  double settle_gain_abs = kSettleGainAbs;
};
// Throws std::invalid_argument naming the field, its value and the violated bound.
void validate(const SummaryOptions& options);

enum class Optimum {
  kNone,              // no analytic optimum known for this cell
  kTwist,             // angles, a uniform twist: θ* = β (+ 360° k)
  kCriticalDamping,   // gains, K_p fixed: k_d* constant per cell
  kCriticalManifold,  // gains, K_p learned: k_d* = 2√(K_p J) − … per run
};
const char* optimum_name(Optimum o);

struct ParamSummary {
  std::string name;                     // "agent.param", e.g. "machine.theta"
  std::string units;                    // display units ("deg" for angles)
  bool angle = false;                   // an angle (the scenario's summary says), shown in degrees
  Location theta_final;                 // over the kept runs [display units]
};

struct CellSummary {
  std::int32_t cell = 0;
  std::vector<std::string> axis_names;  // sweep-axis variables, the study's order
  std::vector<std::string> axis_values; // this cell's value on each, as text (%g for numbers)
  std::vector<bool> axis_numeric;       // per axis: a numeric axis (its value in axis_numbers)
  std::vector<double> axis_numbers;     // numeric axes: the exact value; NaN for a label axis
  std::int64_t runs = 0;                // runs of the cell in the file
  std::int64_t converged = 0, max_updates = 0, budget = 0, diverged = 0, pending = 0;
  std::vector<ParamSummary> params;     // one per parameter, file order

  Optimum optimum = Optimum::kNone;
  double optimum_value = 0;             // β [deg] or k_d*; NaN when none or per-run (manifold)
  Location error;                       // over kept runs: wrapped error [deg] or k_d − k_d*
  std::int64_t winding_zero = 0, winding_plus_one = 0, winding_minus_one = 0, winding_other = 0;  // kept runs
  double tolerance = 0;                 // the "within" band: degrees, or the relative gain band
  Share within;                         // share of the kept runs within the band, Wilson CI

  bool generic = false;                 // a scenario that declares no summary (header comment)
  Location return_final, steps;         // generic: over kept runs, final loop's mean return and n_steps

  Location settle_updates, settle_episodes;  // over kept runs; median and quartiles are reported
  double settle_angle_tol_deg = 0, settle_gain_rel = 0, settle_gain_abs = 0;  // the tolerances used
};

// A kept run (the header comment): finished and not diverged.
constexpr bool is_kept(hmco::Status s) {
  return s == hmco::Status::kConverged || s == hmco::Status::kMaxUpdates || s == hmco::Status::kBudget;
}

// One row per cell, cell order. Needs the traces (read_results with traces = true). Throws
// results::FormatError when the stored config TOML does not parse, std::invalid_argument for bad
// options.
std::vector<CellSummary> summarize(const hmco::results::ResultFile& file, const SummaryOptions& options = {});

// Aligned plain-text table for a terminal: a legend naming the definitions, then one row per cell.
// `title` (e.g. the study name, runs and file) is printed first when non-empty.
std::string format_table(const std::vector<CellSummary>& cells, const SummaryOptions& options = {},
                         const std::string& title = "");
// CSV with a header row, one row per cell; numbers (sweep values too) in the shortest text that reads
// back as the same double; "n/a" where a statistic has no data. The last columns name the bands used.
std::string format_csv(const std::vector<CellSummary>& cells);

}  // namespace hmco::summary
