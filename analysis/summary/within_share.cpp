#include "analysis/summary/within_share.hpp"

#include <limits>

#include "analysis/summary/optimum_error.hpp"
#include "analysis/summary/scenario_summary.hpp"
#include "analysis/summary/summarize.hpp"

namespace hmco::summary {

namespace {

// The structure of the study's result file, as read_results would give it (no runs yet).
results::ResultFile frame_of(const Study& s) {
  results::ResultFile f;
  f.path = "study " + s.name;
  f.updates = s.max_trace_rows();
  f.params = s.num_params();
  f.cells = static_cast<std::int64_t>(s.cells.size());
  f.agents = s.num_agents();
  f.replicates = s.replicates;
  f.study_name = s.name;
  f.config_toml = s.resolved_toml;
  f.param_names = s.param_names();
  f.param_units = s.param_units();
  f.agent_names = s.agent_names();
  for (std::size_t i = 0; i < s.axes.size(); ++i) {
    const SweepAxis& a = s.axes[i];
    results::CellCoordinate c;
    c.variable = a.variable;
    c.config_key = a.key;
    c.numeric = a.numeric;
    for (std::size_t cell = 0; cell < s.cells.size(); ++cell) {
      const auto v = static_cast<std::size_t>(s.cell_index[cell][i]);
      if (a.numeric) c.numbers.push_back(a.numbers[v]);
      else c.labels.push_back(a.labels[v]);
    }
    f.axes.push_back(std::move(c));
  }
  f.outputs = study_output_columns(s);
  return f;
}

toml::table parsed(const std::string& text) { return toml::parse(std::string_view(text)); }  // the loader's own output

}  // namespace

WithinShare::WithinShare(const Study& study)
    : frame_(frame_of(study)), root_(parsed(frame_.config_toml)), config_(frame_, root_),
      scenario_(find_summary(root_.at_path("scenario.kind").value_or(std::string()))),
      info_(param_info(frame_, scenario_ && scenario_->angles)) {}

Share WithinShare::operator()(std::int32_t cell, const std::vector<const RunRecord*>& runs, double confidence) {
  if (!scenario_ || !scenario_->optimum) return wilson(0, 0, confidence);
  results::ResultFile& f = frame_;
  const std::size_t n = runs.size(), p = static_cast<std::size_t>(f.params);
  f.runs = static_cast<std::int64_t>(n);
  f.cell.assign(n, cell);
  f.replicate.resize(n);
  f.status.resize(n);
  f.n_updates.resize(n);
  f.theta_final.resize(n * p);
  f.output_values.assign(f.outputs.size(), {});
  for (std::size_t o = 0; o < f.outputs.size(); ++o)
    if (!f.outputs[o].per_update) f.output_values[o].assign(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<std::int64_t> kept;
  for (std::size_t i = 0; i < n; ++i) {
    const RunRecord& r = *runs[i];
    f.replicate[i] = r.spec.replicate;
    f.status[i] = r.status;
    f.n_updates[i] = r.n_updates;
    std::copy(r.theta_final.begin(), r.theta_final.end(), f.theta_final.begin() + static_cast<std::ptrdiff_t>(i * p));
    for (std::size_t o = 0; o < f.outputs.size() && o < r.outputs.size(); ++o)
      if (!f.outputs[o].per_update && r.outputs[o].size() == 1) f.output_values[o][i] = r.outputs[o][0];
    if (is_kept(r.status)) kept.push_back(static_cast<std::int64_t>(i));
  }
  SummaryOptions options;  // the bands of `hmco summarize`'s defaults
  options.confidence = confidence;
  const OptimumError e = scenario_->optimum(SummaryCell{f, info_, kept, config_, cell, options});
  return wilson(e.hits, e.judged, confidence);
}

}  // namespace hmco::summary
