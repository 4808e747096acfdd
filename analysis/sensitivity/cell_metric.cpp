#include "analysis/sensitivity/cell_metric.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>

#include "analysis/results/schema.hpp"
#include "analysis/summary/summary_columns.hpp"

namespace hmco::sensitivity {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A CSV value as a number: NaN for "n/a", false when it is text.
bool csv_value_number(const std::string& text, double* out) {
  if (text == "n/a") return *out = kNaN, true;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *out);
  return ec == std::errc() && ptr == end;
}

// The summary's numeric columns (every cell's value a number or n/a), in column order.
std::vector<summary::SummaryColumn> numeric_columns(const std::vector<summary::CellSummary>& cells) {
  std::vector<summary::SummaryColumn> out;
  if (cells.empty()) return out;
  for (summary::SummaryColumn& c : summary::summary_columns(cells.front(), summary::SummaryOptions{})) {
    if (c.csv.empty() || c.csv == "cell") continue;
    bool numeric = true;
    double v = 0;
    for (const summary::CellSummary& s : cells) numeric = numeric && csv_value_number(c.csv_value(s), &v);
    if (numeric) out.push_back(std::move(c));
  }
  return out;
}

// The per-run values of variable `name` at each run, or empty when the file has no such variable.
std::vector<double> run_values(const results::ResultFile& f, std::string_view name) {
  std::vector<double> out;
  const auto copy = [&](const auto& v) { out.assign(v.begin(), v.end()); };
  for (const results::RunVariable& v : results::kRunVariables) {
    if (v.name != name || v.rank != 1) continue;
    switch (v.id) {
      case results::RunVar::kNUpdates: copy(f.n_updates); break;
      case results::RunVar::kNEpisodes: copy(f.n_episodes); break;
      case results::RunVar::kNSteps: copy(f.n_steps); break;
      case results::RunVar::kNSkippedLoops: copy(f.n_skipped_loops); break;
      default: break;  // cell, replicate, status: labels of a run, not outcomes
    }
    return out;
  }
  for (std::size_t i = 0; i < f.outputs.size(); ++i) {
    if (f.outputs[i].name != name || f.output_values[i].empty()) continue;
    const std::vector<double>& x = f.output_values[i];
    if (!f.outputs[i].per_update) return x;
    out.assign(static_cast<std::size_t>(f.runs), kNaN);
    for (std::int64_t r = 0; r < f.runs; ++r) {
      const std::int64_t last = f.n_updates[static_cast<std::size_t>(r)];
      if (last >= 0 && last < f.updates) out[static_cast<std::size_t>(r)] = x[f.trace_index(r, last)];
    }
    return out;
  }
  return out;
}

std::string allowed_names(const results::ResultFile& f, const std::vector<summary::SummaryColumn>& columns) {
  std::string text = "a numeric column of `hmco summarize --csv` (";
  for (std::size_t i = 0; i < columns.size(); ++i) text += (i ? ", " : "") + columns[i].csv;
  text += ") or var:NAME with NAME one of";
  std::string sep = " ";
  for (const results::RunVariable& v : results::kRunVariables)
    if (v.rank == 1 && !run_values(f, v.name).empty()) text += sep + std::string(v.name), sep = ", ";
  for (const OutputColumn& o : f.outputs) text += sep + o.name, sep = ", ";
  return text;
}

}  // namespace

std::string default_metric(const std::vector<summary::CellSummary>& cells) {
  for (const summary::CellSummary& s : cells)
    if (s.optimum != summary::Optimum::kNone) return "within_share";
  return "return_final_mean";
}

CellMetric cell_metric(const results::ResultFile& f, const std::vector<summary::CellSummary>& cells,
                       const std::string& name) {
  CellMetric m;
  m.name = name.empty() ? default_metric(cells) : name;
  const std::vector<summary::SummaryColumn> columns = numeric_columns(cells);
  if (m.name.starts_with(kVariablePrefix)) {
    const std::vector<double> x = run_values(f, std::string_view(m.name).substr(kVariablePrefix.size()));
    if (x.empty())
      throw results::FormatError("--metric " + m.name + ": " + f.path + " has no such per-run variable; allowed: " +
                                 allowed_names(f, columns));
    std::vector<double> sum(static_cast<std::size_t>(f.cells), 0.0), n = sum;
    for (std::int64_t r = 0; r < f.runs; ++r) {
      const Status st = f.status[static_cast<std::size_t>(r)];
      const std::int32_t c = f.cell[static_cast<std::size_t>(r)];
      const double v = x[static_cast<std::size_t>(r)];
      if (st == Status::kPending || st == Status::kDiverged || c < 0 || c >= f.cells || !std::isfinite(v)) continue;
      sum[static_cast<std::size_t>(c)] += v;
      n[static_cast<std::size_t>(c)] += 1;
    }
    for (std::size_t c = 0; c < sum.size(); ++c) m.values.push_back(n[c] > 0 ? sum[c] / n[c] : kNaN);
    return m;
  }
  for (const summary::SummaryColumn& c : columns) {
    if (c.csv != m.name) continue;
    for (const summary::CellSummary& s : cells) {
      double v = kNaN;
      csv_value_number(c.csv_value(s), &v);
      m.values.push_back(v);
    }
    return m;
  }
  throw results::FormatError("--metric " + m.name + ": not a metric of " + f.path + "; allowed: " +
                             allowed_names(f, columns));
}

}  // namespace hmco::sensitivity
