#include "studies/config/grid.hpp"

#include <algorithm>

// Header-only: the schema's reserved names without linking hmco_results.
#include "analysis/results/reserved_names.hpp"
#include "studies/config/cell_builder.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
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

void expand_grid(const toml::table& base, ScenarioKind kind, const std::vector<AxisDef>& axes, Study* study) {
  const std::vector<std::string> variables = axis_variables(axes);
  std::int64_t n_cells = 1;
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
    n_cells *= static_cast<std::int64_t>(a.values->size());
    if (n_cells > kMaxCells) {
      throw ConfigError("sweep", "sweep expands to more than " + std::to_string(kMaxCells) +
                                     " cells: allowed at most " + std::to_string(kMaxCells));
    }
    study->axes.push_back(std::move(axis));
  }

  study->cells.clear();
  study->cell_index.clear();
  for (std::int64_t c = 0; c < n_cells; ++c) {
    std::vector<int> index(axes.size());
    std::int64_t rest = c;
    for (std::size_t i = axes.size(); i-- > 0;) {  // last axis fastest
      const auto n = static_cast<std::int64_t>(axes[i].values->size());
      index[i] = static_cast<int>(rest % n);
      rest /= n;
    }
    toml::table cell = base;
    std::string where;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      set_at(cell, axes[i].key, *axes[i].values->get(static_cast<std::size_t>(index[i])));
      where += (where.empty() ? "" : ", ") + axes[i].key + " = " +
               toml_value_text(*axes[i].values->get(static_cast<std::size_t>(index[i])));
    }
    fill_derived_defaults(cell, kind, {});
    try {
      study->cells.push_back(build_cell(cell, kind));
    } catch (const ConfigError& e) {
      if (axes.empty()) throw;
      throw ConfigError(e.key(), e.message() + " (in sweep cell " + std::to_string(c) + ": " + where + ")");
    }
    study->cell_index.push_back(std::move(index));
  }
}

}  // namespace hmco::config
