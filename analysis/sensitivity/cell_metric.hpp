#pragma once
// The outcome whose variance the indices decompose: one number per cell of a result file.
// - A column of `hmco summarize --csv` that holds numbers (analysis/summary/summary_columns.hpp,
//   the one column list): within_share, settle_episodes_median, error_median, error_mean,
//   return_final_mean, <param>_mean, ... — the summary's per-cell statistics, read from the
//   summary itself ("n/a" is NaN).
// - "var:NAME": the mean over the cell's kept runs (finished, not diverged; summarize.hpp) of a
//   per-run variable with a finite value: n_updates, n_episodes, n_steps, n_skipped_loops or a
//   scenario output; an output per update is taken at the run's last trace row (row n_updates).
//   NaN for a cell without such a run.
// - Default (empty name): within_share when some cell has an optimum to be within, else
//   return_final_mean.
#include <string>
#include <string_view>
#include <vector>

#include "analysis/results/result_reader.hpp"
#include "analysis/summary/summarize.hpp"

namespace hmco::sensitivity {

inline constexpr std::string_view kVariablePrefix = "var:";

struct CellMetric {
  std::string name;            // as resolved (the default made explicit)
  std::vector<double> values;  // (cells)
};

std::string default_metric(const std::vector<summary::CellSummary>& cells);

// Throws results::FormatError (the commands' exit 2) naming the metric and the names allowed when
// `name` is none of the above.
CellMetric cell_metric(const results::ResultFile& file, const std::vector<summary::CellSummary>& cells,
                       const std::string& name);

}  // namespace hmco::sensitivity
