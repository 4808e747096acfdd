// summarize(): the per-cell rows of a result file (definitions in summarize.hpp). The pieces live
// next to it: cell_config (a key's value per cell), scenario_summary (a scenario's angles and its
// error against the optimum, from its folder), settle_time (learning time), summary_columns / summary_format (table and CSV).
#include "analysis/summary/summarize.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "analysis/summary/cell_config.hpp"
#include "analysis/summary/optimum_error.hpp"
#include "analysis/summary/run_params.hpp"
#include "analysis/summary/scenario_summary.hpp"
#include "analysis/summary/settle_time.hpp"
#include "engine/toml_limits.hpp"

namespace hmco::summary {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using hmco::results::CellCoordinate;
using hmco::results::FormatError;
using hmco::results::ResultFile;

// The study config stored in the file. toml++ recurses per key part: the text is bounded first.
toml::table stored_config(const ResultFile& f) {
  const TomlScan limits = scan_toml(f.config_toml);
  if (!limits.error.empty())
    throw FormatError(toml_limit_message(limits, f.path + ": root attribute 'config_toml'"));
  try {
    return toml::parse(std::string_view(f.config_toml), std::string_view(f.path + ":config_toml"));
  } catch (const toml::parse_error& e) {
    throw FormatError(f.path + ": root attribute 'config_toml' is not valid TOML: " + std::string(e.description()));
  }
}

// Runs of each cell: cell(run) (cell-major; a precision study's file is ragged, FORMAT.md §4.4); a
// pending run has no `cell` and belongs to cell run // replicates (only fixed studies have pending runs).
std::vector<std::vector<std::int64_t>> runs_by_cell(const ResultFile& f) {
  std::vector<std::vector<std::int64_t>> runs_of(static_cast<std::size_t>(f.cells));
  for (std::int64_t r = 0; r < f.runs; ++r) {
    std::int64_t c = f.cell[static_cast<std::size_t>(r)];
    if (f.status[static_cast<std::size_t>(r)] == Status::kPending || c < 0 || c >= f.cells)
      c = f.replicates > 0 ? r / f.replicates : -1;
    if (c >= 0 && c < f.cells) runs_of[static_cast<std::size_t>(c)].push_back(r);
  }
  return runs_of;
}

// The cell's value on each sweep axis, as text (%g for numbers) and as a number.
void set_axes(const ResultFile& f, std::int32_t c, CellSummary* s) {
  for (const CellCoordinate& a : f.axes) {
    s->axis_names.push_back(a.variable);
    s->axis_numeric.push_back(a.numeric);
    if (a.numeric) {
      const double v = a.numbers[static_cast<std::size_t>(c)];
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", v);
      s->axis_values.emplace_back(buf);
      s->axis_numbers.push_back(v);
    } else {
      s->axis_values.push_back(a.labels[static_cast<std::size_t>(c)]);
      s->axis_numbers.push_back(kNaN);
    }
  }
}

// Counts the cell's runs by status and returns the kept ones (finished, not diverged).
std::vector<std::int64_t> count_statuses(const ResultFile& f, const std::vector<std::int64_t>& runs, CellSummary* s) {
  std::vector<std::int64_t> kept;
  for (std::int64_t r : runs) {
    ++s->runs;
    const Status status = f.status[static_cast<std::size_t>(r)];
    switch (status) {
      case Status::kConverged: ++s->converged; break;
      case Status::kMaxUpdates: ++s->max_updates; break;
      case Status::kBudget: ++s->budget; break;
      case Status::kDiverged: ++s->diverged; break;
      case Status::kPending: ++s->pending; break;
    }
    if (is_kept(status)) kept.push_back(r);
  }
  return kept;
}

// θ_final per parameter over the kept runs, in display units.
std::vector<ParamSummary> final_thetas(const ResultFile& f, const std::vector<ParamInfo>& info,
                                       const std::vector<std::int64_t>& kept, double confidence) {
  std::vector<ParamSummary> out;
  for (std::int64_t h = 0; h < f.params; ++h) {
    ParamSummary p;
    p.name = f.param_names[static_cast<std::size_t>(h)];
    p.angle = info[static_cast<std::size_t>(h)].angle;
    p.units = p.angle ? "deg" : f.param_units[static_cast<std::size_t>(h)];
    std::vector<double> v;
    for (std::int64_t r : kept) {
      const double x = final_theta(f, r, h) * (p.angle ? kDegPerRad : 1.0);
      if (std::isfinite(x)) v.push_back(x);
    }
    p.theta_final = locate(std::move(v), confidence);
    out.push_back(std::move(p));
  }
  return out;
}

// The generic statistics (summarize.hpp): final return and steps over the kept runs.
void generic_statistics(const ResultFile& f, const std::vector<std::int64_t>& kept, double confidence, CellSummary* s) {
  std::vector<double> returns, steps;
  for (std::int64_t r : kept) {
    const std::int64_t last = f.n_updates[static_cast<std::size_t>(r)];
    if (last >= 1 && last < f.updates) {
      const double g = f.return_mean[f.trace_index(r, last)];
      if (std::isfinite(g)) returns.push_back(g);
    }
    steps.push_back(static_cast<double>(f.n_steps[static_cast<std::size_t>(r)]));
  }
  s->generic = true;
  s->return_final = locate(std::move(returns), confidence);
  s->steps = locate(std::move(steps), confidence);
}

}  // namespace

void validate(const SummaryOptions& o) {
  auto need = [](bool ok, const char* field, double value, const char* bound) {
    if (!ok) throw std::invalid_argument(std::string("SummaryOptions.") + field + " = " + std::to_string(value) +
                                         ": must be " + bound);
  };
  need(o.confidence > 0 && o.confidence < 1, "confidence", o.confidence, "in (0, 1)");
  need(o.angle_tolerance_deg > 0, "angle_tolerance_deg", o.angle_tolerance_deg, "> 0");
  need(o.gain_tolerance_rel > 0, "gain_tolerance_rel", o.gain_tolerance_rel, "> 0");
  need(o.settle_angle_tol_deg > 0, "settle_angle_tol_deg", o.settle_angle_tol_deg, "> 0");
  need(o.settle_gain_rel >= 0, "settle_gain_rel", o.settle_gain_rel, ">= 0");
  need(o.settle_gain_abs >= 0, "settle_gain_abs", o.settle_gain_abs, ">= 0");
}

const char* optimum_name(Optimum o) {
  switch (o) {
    case Optimum::kNone: return "none";
    case Optimum::kTwist: return "twist";
    case Optimum::kCriticalDamping: return "critical_damping";
    case Optimum::kCriticalManifold: return "critical_manifold";
  }
  return "?";
}

std::vector<CellSummary> summarize(const ResultFile& f, const SummaryOptions& o) {
  validate(o);
  if (f.theta.size() != static_cast<std::size_t>(f.runs * f.updates * f.params) ||
      f.n_loop_episodes.size() != static_cast<std::size_t>(f.runs * f.updates))
    throw std::invalid_argument("summarize: " + f.path + " was read without traces");

  const toml::table root = stored_config(f);
  const CellConfig config(f, root);
  const std::string kind = root.at_path("scenario.kind").value_or(std::string());
  const ScenarioSummary* scenario = find_summary(kind);
  const std::vector<ParamInfo> info = param_info(f, scenario && scenario->angles);
  const std::vector<std::vector<std::int64_t>> runs_of = runs_by_cell(f);

  std::vector<CellSummary> out;
  for (std::int32_t c = 0; c < f.cells; ++c) {
    CellSummary s;
    s.cell = c;
    set_axes(f, c, &s);
    s.settle_angle_tol_deg = o.settle_angle_tol_deg;
    s.settle_gain_rel = o.settle_gain_rel;
    s.settle_gain_abs = o.settle_gain_abs;
    const std::vector<std::int64_t> kept = count_statuses(f, runs_of[static_cast<std::size_t>(c)], &s);
    s.params = final_thetas(f, info, kept, o.confidence);

    OptimumError e =
        scenario && scenario->optimum ? scenario->optimum(SummaryCell{f, info, kept, config, c, o}) : no_optimum();
    s.optimum = e.optimum;
    s.optimum_value = e.value;
    s.tolerance = e.tolerance;
    s.winding_zero = e.winding_zero, s.winding_plus_one = e.winding_plus_one;
    s.winding_minus_one = e.winding_minus_one, s.winding_other = e.winding_other;
    s.error = locate(std::move(e.errors), o.confidence);
    s.within = wilson(e.hits, e.judged, o.confidence);

    if (!scenario) generic_statistics(f, kept, o.confidence, &s);

    SettleTimes settle = settle_times(f, info, kept, o);
    s.settle_updates = locate(std::move(settle.updates), o.confidence);
    s.settle_episodes = locate(std::move(settle.episodes), o.confidence);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace hmco::summary
