#pragma once
// What `hmco summarize` knows of one scenario, keyed by the scenario.kind stored in the result file:
// whether its "rad" parameters are angles (shown and judged in degrees) and the error of a cell's
// kept runs against its analytic optimum. Each scenario that has one declares it in its own folder,
// engine/scenarios/<name>/<name>_summary.cpp, as `ScenarioSummary <name>_summary()`; the build lists
// every such file (analysis/summary/CMakeLists.txt), so no file here names a scenario. A kind with
// none (a plugin's, the bandit's) gets the generic statistics (summarize.hpp).
#include <cstdint>
#include <string_view>
#include <vector>

#include "analysis/summary/cell_config.hpp"
#include "analysis/summary/optimum_error.hpp"
#include "analysis/summary/run_params.hpp"
#include "analysis/summary/summarize.hpp"

namespace hmco::summary {

// One cell of a result file as a scenario's optimum sees it.
struct SummaryCell {
  const results::ResultFile& file;
  const std::vector<ParamInfo>& info;      // one per parameter, file order
  const std::vector<std::int64_t>& kept;   // the cell's kept runs (summarize.hpp)
  const CellConfig& config;                // the cell's config values
  std::int32_t cell = 0;
  const SummaryOptions& options;           // the bands
};

struct ScenarioSummary {
  std::string_view name;                   // scenario.kind
  bool angles = false;                     // parameters in "rad" are angles, shown and judged in degrees
  // The error of the cell's kept runs against the optimum; no_optimum() where none is known.
  OptimumError (*optimum)(const SummaryCell& cell) = nullptr;
};

// The summary of scenario `kind`, or nullptr for a kind that declares none.
const ScenarioSummary* find_summary(std::string_view kind);

}  // namespace hmco::summary
