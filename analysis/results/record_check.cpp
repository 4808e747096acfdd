#include "analysis/results/record_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/limits.hpp"
#include "analysis/results/run_columns.hpp"

namespace hmco::results {

RecordShape record_shape(const Study& study) {
  bool episodes = false;
  for (const CellOptions& c : study.cells) episodes = episodes || c.record_episodes;
  RecordShape s;
  s.runs = study.num_runs();
  s.replicates = study.replicates;
  s.updates = study.max_trace_rows();
  s.params = study.num_params();
  s.agents = study.num_agents();
  s.episodes = episodes ? std::max<std::int64_t>(study.max_episode_rows(), 1) : 0;
  s.outputs = study_output_columns(study);
  return s;
}

RecordShape file_shape(const Study& study, const PrecisionCells* precision) {
  RecordShape s = record_shape(study);
  if (precision == nullptr) return s;
  s.cell_first = precision->first_runs();
  s.runs = s.cell_first.back();
  return s;
}

std::string shape_problem(const RecordShape& s) {
  const auto outside = [](const char* name, std::int64_t value, std::int64_t lo, std::int64_t hi) -> std::string {
    if (value >= lo && value <= hi) return {};
    return std::string(name) + " = " + std::to_string(value) + ", allowed [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]";
  };
  for (const std::string& problem :
       {outside("runs", s.runs, 1, limits::kMaxRuns), outside("replicates", s.replicates, 1, limits::kMaxReplicates),
        outside("updates (trace rows)", s.updates, 1, limits::kMaxTraceRows),
        outside("params", s.params, 1, limits::kMaxParams), outside("agents", s.agents, 1, limits::kMaxAgents),
        outside("episodes", s.episodes, 0, limits::kMaxEpisodes)})
    if (!problem.empty()) return problem;
  if (!s.cell_first.empty()) {  // ragged: cells, and every cell's runs within [0, replicates]
    if (std::string problem = outside("cells", static_cast<std::int64_t>(s.cell_first.size()) - 1, 1, limits::kMaxCells);
        !problem.empty())
      return problem;
    if (s.cell_first.front() != 0 || s.cell_first.back() != s.runs)
      return "the cells' runs add up to " + std::to_string(s.cell_first.back() - s.cell_first.front()) + ", not runs = " +
             std::to_string(s.runs);
    for (std::size_t c = 0; c + 1 < s.cell_first.size(); ++c)
      if (std::string problem = outside(("runs of cell " + std::to_string(c)).c_str(),
                                        s.cell_first[c + 1] - s.cell_first[c], 0, s.replicates);
          !problem.empty())
        return problem;
    return {};
  }
  if (s.runs % s.replicates != 0)
    return "runs = " + std::to_string(s.runs) + " is not a multiple of replicates = " + std::to_string(s.replicates);
  return outside("cells (runs / replicates)", s.runs / s.replicates, 1, limits::kMaxCells);
}

namespace {

bool has_dim(const RunVariable& v, Dim dim) {
  for (int d = 1; d < v.rank; ++d)
    if (v.dims[static_cast<std::size_t>(d)] == dim) return true;
  return false;
}

// "" or the first row column (schema order) whose size does not fit: a row over `episode` may be
// shorter than the file's (episodes of a run that stopped early), every other row is exactly its
// length, or empty where the column allows it.
std::string size_problem(RunRecord& r, const RecordShape& shape) {
  const std::size_t rows = static_cast<std::size_t>(r.rows);
  std::string problem;
  const auto row = [&]<class T>(const RowColumn<T>& c) {
    if (!problem.empty()) return;
    const RunVariable& v = run_variable(c.id);
    const std::size_t size = c.field(r).size(), expected = record_length(v, rows, shape);
    if (has_dim(v, Dim::kEpisode)) {
      if (size > expected)
        problem = std::to_string(size) + " values in " + std::string(v.name) + ", the file holds at most " +
                  std::to_string(expected);
    } else if (size != expected && !(c.may_be_empty && size == 0)) {
      problem = std::string(v.name) + " has " + std::to_string(size) + " values, expected " + std::to_string(expected) +
                (c.may_be_empty ? " (or none)" : "");
    }
  };
  const auto scalar = [](const auto&) {};
  for_each_run_column(scalar, row);
  if (!problem.empty()) return problem;
  if (r.outputs.size() != shape.outputs.size())
    return "the record has " + std::to_string(r.outputs.size()) + " scenario outputs, the study " +
           std::to_string(shape.outputs.size());
  for (std::size_t o = 0; o < shape.outputs.size(); ++o) {
    const std::size_t size = r.outputs[o].size(), expected = output_length(shape.outputs[o], rows);
    if (size != expected && size != 0)
      return shape.outputs[o].name + " has " + std::to_string(size) + " values, expected " + std::to_string(expected) +
             " (or none)";
  }
  return problem;
}

template <class T>
bool all_padding(const std::vector<T>& v, std::size_t from) {
  for (std::size_t i = from; i < v.size(); ++i) {
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isnan(v[i])) return false;
    } else if (v[i] != T{-1}) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::size_t record_length(const RunVariable& v, std::size_t rows, const RecordShape& s) {
  std::size_t n = 1;
  for (int d = 1; d < v.rank; ++d) {
    switch (v.dims[static_cast<std::size_t>(d)]) {
      case Dim::kUpdate: n *= rows; break;
      case Dim::kParam: n *= static_cast<std::size_t>(s.params); break;
      case Dim::kAgent: n *= static_cast<std::size_t>(s.agents); break;
      case Dim::kEpisode: n *= static_cast<std::size_t>(s.episodes); break;
      case Dim::kRun:
      case Dim::kCell: break;  // not an inner dimension of any run variable (schema.hpp)
    }
  }
  return n;
}

std::pair<std::int64_t, std::int64_t> RecordShape::cell_replicate(std::int64_t run) const {
  if (cell_first.empty()) return {run / replicates, run % replicates};
  // The last cell whose first run is ≤ run (cells without runs share their first run with the next).
  const auto next = std::upper_bound(cell_first.begin(), cell_first.end() - 1, run);
  const std::int64_t cell = (next - cell_first.begin()) - 1;
  return {cell, run - cell_first[static_cast<std::size_t>(cell)]};
}

std::string record_problem(const RunRecord& r, const RecordShape& shape) {
  const std::int64_t run = r.spec.run;
  const std::string who = "run " + std::to_string(run) + ": ";
  if (run < 0 || run >= shape.runs) return who + "run index outside [0, " + std::to_string(shape.runs) + ")";
  if (const auto [cell, replicate] = shape.cell_replicate(run); r.spec.cell != cell || r.spec.replicate != replicate)
    return who + "cell/replicate (" + std::to_string(r.spec.cell) + ", " + std::to_string(r.spec.replicate) +
           ") do not match the run index";
  const auto s = static_cast<int>(r.status);
  if (s < 0 || s > 3) return who + "status " + std::to_string(s) + " is not a finished status (0..3)";
  if (r.n_updates < 0 || r.n_updates >= shape.updates)
    return who + "n_updates = " + std::to_string(r.n_updates) + " outside [0, " + std::to_string(shape.updates - 1) + "]";
  if (r.rows < 1 || r.rows > shape.updates)
    return who + "rows = " + std::to_string(r.rows) + " outside [1, " + std::to_string(shape.updates) + "]";
  if (r.n_updates + 1 > r.rows)
    return who + "n_updates = " + std::to_string(r.n_updates) + " but the trace has " + std::to_string(r.rows) + " rows";
  if (r.n_episodes < 0 || r.n_steps < 0 || r.n_skipped < 0)
    return who + "negative count (n_episodes " + std::to_string(r.n_episodes) + ", n_steps " +
           std::to_string(r.n_steps) + ", n_skipped_loops " + std::to_string(r.n_skipped) + ")";
  const std::size_t p = static_cast<std::size_t>(shape.params);
  // The columns' accessors take a mutable record (the reader fills records through them); nothing
  // here writes through them.
  RunRecord& record = const_cast<RunRecord&>(r);
  if (std::string problem = size_problem(record, shape); !problem.empty()) return who + problem;
  // The engine keeps a trace up to its last finite update: rows 0..n_updates finite, the rest padding.
  const std::size_t used = static_cast<std::size_t>(r.n_updates + 1);
  for (std::size_t i = 0; i < used * p; ++i)
    if (!std::isfinite(r.theta[i]))
      return who + "theta is not finite at update " + std::to_string(i / p) + " (n_updates = " +
             std::to_string(r.n_updates) + ")";
  bool padded = true;  // every trace column (dimension `update`), the scenario's outputs included
  const auto row = [&]<class T>(const RowColumn<T>& c) {
    const RunVariable& v = run_variable(c.id);
    if (is_trace(c.id)) padded = padded && all_padding(c.field(record), record_length(v, used, shape));
  };
  const auto scalar = [](const auto&) {};
  for_each_run_column(scalar, row);
  for (std::size_t o = 0; o < shape.outputs.size(); ++o)
    if (shape.outputs[o].per_update) padded = padded && all_padding(r.outputs[o], used);
  if (!padded) return who + "the trace holds values after update n_updates = " + std::to_string(r.n_updates);
  if (std::memcmp(r.theta_final.data(), r.theta.data() + (used - 1) * p, p * sizeof(double)) != 0)
    return who + "theta_final differs from theta at update n_updates = " + std::to_string(r.n_updates);
  return {};
}

}  // namespace hmco::results
