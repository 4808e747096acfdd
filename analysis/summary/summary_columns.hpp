#pragma once
// The one column list of `hmco summarize`: every column of the CSV and of the terminal table, in
// order. A column may be in both (one header and one value function each) or in only one: the table
// shows a condensed subset ("median (IQR)", "[ci_low, ci_high]") of the CSV's fields.
#include <functional>
#include <string>
#include <vector>

#include "analysis/summary/summarize.hpp"

namespace hmco::summary {

struct SummaryColumn {
  std::string csv;    // CSV header; empty: not a CSV column
  std::string table;  // table header; empty: not a table column
  bool left = false;  // table: left-aligned (a text column)
  std::function<std::string(const CellSummary&)> csv_value, table_value;
};

// The columns for rows shaped like `first` (its axes, parameters and optimum; every row of one file
// has the same shape); `options` supplies the bands and confidence named in table headers.
std::vector<SummaryColumn> summary_columns(const CellSummary& first, const SummaryOptions& options);

}  // namespace hmco::summary
