#include "studies/config/grid.hpp"

#include <algorithm>

// Header-only: the schema's reserved names without linking hmco_results.
#include "analysis/results/reserved_names.hpp"
#include "studies/config/cell_builder.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/config/toml_text.hpp"
#include "studies/config/value_check.hpp"

namespace hmco::config {

namespace {

std::string underscored(std::string s) {
  std::replace(s.begin(), s.end(), '.', '_');
  return s;
}

// Drop the section: "scenario.twist_deg" → "twist_deg", "agents.machine.init.kd" → "machine_init_kd".
std::string short_variable(const std::string& key) { return underscored(join_path(split_path(key), 1)); }

std::string label_of(const toml::node& v) {
  if (auto s = v.as_string()) return s->get();
  return toml_value_text(v);
}

}  // namespace

std::vector<std::string> axis_variables(const std::vector<AxisDef>& axes) {
  std::vector<std::string> names;
  for (const AxisDef& a : axes) names.push_back(short_variable(a.key));
  std::vector<std::string> out = names;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const bool clash =
        results::is_reserved_name(names[i]) || std::count(names.begin(), names.end(), names[i]) > 1;
    if (clash) out[i] = underscored(axes[i].key);
  }
  return out;
}

std::int64_t grid_cells(const std::vector<AxisDef>& axes, std::int64_t points) {
  std::int64_t n_cells = points;  // ≤ kMaxCells (design_config.cpp)
  for (const AxisDef& a : axes) {
    n_cells *= static_cast<std::int64_t>(a.values->size());  // both factors ≤ kMaxCells: no overflow
    if (n_cells > kMaxCells) {
      const std::string what = points > 1 ? "sweep × " + std::to_string(points) + " design points expands" : "sweep expands";
      throw ConfigError("sweep", what + " to more than " + std::to_string(kMaxCells) + " cells: allowed at most " +
                                     std::to_string(kMaxCells));
    }
  }
  return n_cells;
}

StudyDesign study_design(const DesignConfig& design, std::size_t first_factor) {
  StudyDesign d;
  d.method = design.method_name();
  d.samples = design.draws.samples;
  d.seed = design.draws.seed;
  d.scramble = design.draws.scramble;
  d.levels = design.draws.method == DesignMethod::kMorris ? design.draws.levels : 0;
  d.points = design.points;
  d.first_factor = first_factor;
  return d;
}

void expand_grid(const toml::table& base, ScenarioKind kind, const std::vector<AxisDef>& sweep,
                 const DesignConfig* design, Study* study, const std::atomic<bool>* stop) {
  const bool has_factors = design != nullptr && !design->factors.empty();
  const std::int64_t points = has_factors ? design->points : 1;
  const std::int64_t n_cells = grid_cells(sweep, points);
  // The design's factors are axes whose values are the points, all indexed by the point.
  const std::vector<toml::array> factor_values = has_factors ? design_values(*design) : std::vector<toml::array>{};
  std::vector<AxisDef> axes = sweep;
  if (has_factors)
    for (std::size_t j = 0; j < design->factors.size(); ++j)
      axes.push_back({design->factors[j].key, design->factors[j].spec, &factor_values[j]});
  const std::vector<std::string> variables = axis_variables(axes);
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const AxisDef& a = axes[i];
    SweepAxis axis;
    axis.key = a.key;
    axis.variable = variables[i];
    axis.numeric = a.spec->type == ValueType::kInt || a.spec->type == ValueType::kFloat;
    for (const toml::node& v : *a.values) {
      if (axis.numeric) axis.numbers.push_back(number_of(v));
      axis.labels.push_back(label_of(v));
    }
    study->axes.push_back(std::move(axis));
  }
  if (design != nullptr && design->draws.method != DesignMethod::kGrid)
    study->design = study_design(*design, sweep.size());

  // A cell is the base with its axis values set and its derived defaults filled. The cells are made
  // in one working tree: each sets its axis values over the last cell's and drops the last cell's
  // derived defaults before deriving its own. Copying the whole tree per cell, [sweep] table (every
  // axis value) and study text included, made the expansion quadratic.
  toml::table cell = base;
  cell.erase("sweep");
  cell.erase("design");
  cell.erase("study");  // study-level keys are no part of a cell
  std::vector<std::string> derived;
  study->cells.clear();
  study->cell_index.clear();
  study->cells.reserve(static_cast<std::size_t>(n_cells));
  study->cell_index.reserve(static_cast<std::size_t>(n_cells));
  for (std::int64_t c = 0; c < n_cells; ++c) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed))
      throw LoadInterrupted("interrupted while expanding the sweep (cell " + std::to_string(c) + " of " +
                            std::to_string(n_cells) + ")");
    std::vector<int> index(axes.size());
    const auto point = static_cast<int>(c % points);  // the design point moves fastest
    for (std::size_t i = sweep.size(); i < axes.size(); ++i) index[i] = point;
    std::int64_t rest = c / points;
    for (std::size_t i = sweep.size(); i-- > 0;) {  // last sweep axis fastest
      const auto n = static_cast<std::int64_t>(axes[i].values->size());
      index[i] = static_cast<int>(rest % n);
      rest /= n;
    }
    for (const std::string& path : derived) erase_at(cell, path);
    for (std::size_t i = 0; i < axes.size(); ++i)
      set_at(cell, axes[i].key, *axes[i].values->get(static_cast<std::size_t>(index[i])));
    derived = fill_derived_defaults(cell, kind, {});
    try {
      study->cells.push_back(build_cell(cell, kind));
    } catch (const ConfigError& e) {
      if (axes.empty()) throw;
      std::string where;  // built only for the message
      for (std::size_t i = 0; i < axes.size(); ++i)
        where += (where.empty() ? "" : ", ") + axes[i].key + " = " +
                 toml_value_text(*axes[i].values->get(static_cast<std::size_t>(index[i])));
      const std::string which = has_factors ? "cell " + std::to_string(c) + " (design point " +
                                                  std::to_string(point) + ")"
                                            : "sweep cell " + std::to_string(c);
      throw ConfigError(e.key(), e.message() + " (in " + which + ": " + where + ")");
    }
    study->cell_index.push_back(std::move(index));
  }
}

}  // namespace hmco::config
