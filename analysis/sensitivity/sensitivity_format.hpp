#pragma once
// `hmco sensitivity`'s output: an aligned table for a terminal and CSV (one row per sweep group and
// factor; numbers as `hmco summarize` writes them, analysis/summary/summary_text.hpp).
#include <string>
#include <vector>

#include "analysis/sensitivity/design_indices.hpp"

namespace hmco::sensitivity {

struct SensitivityReport {
  std::string title;                                   // printed first when non-empty
  std::string method, metric;                          // design_method, the metric's name
  std::vector<std::string> factors;                    // design factors, factor order
  std::vector<std::string> group_axes;                 // the sweep axes crossed with the design
  std::vector<std::vector<std::string>> group_values;  // per group: its value on each of them
  std::vector<GroupIndices> groups;
  BootstrapOptions bootstrap;                          // saltelli: how the CIs were made
};

std::string format_table(const SensitivityReport& report);
// Columns: the group axes, factor, then S1, S1_low, S1_high, ST, ST_low, ST_high, V, rows_used,
// rows_dropped, note (saltelli) or mu_star, mu, sigma, effects, dropped (morris).
std::string format_csv(const SensitivityReport& report);

}  // namespace hmco::sensitivity
