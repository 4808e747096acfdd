#pragma once
// The `within` share of `hmco summarize` (summarize.hpp) for one cell's runs held in memory, for the
// precision rule of `hmco run` ([study.precision], engine/study.hpp): the same code computes it —
// the scenario's optimum (scenario_summary.hpp) judges the cell's kept runs and statistics.hpp's
// Wilson interval bounds the share — on a ResultFile built from the study and the runs' records
// instead of one read from disk. Only the per-run values an optimum reads are filled in (status,
// n_updates, θ_final, the per-run scenario outputs such as human_x_final); the traces and the
// per-update outputs are not held (ResultFile::output gives nullptr for them).
#include <cstdint>
#include <toml++/toml.h>
#include <vector>

#include "analysis/results/result_reader.hpp"
#include "analysis/summary/cell_config.hpp"
#include "analysis/summary/run_params.hpp"
#include "analysis/summary/statistics.hpp"
#include "engine/study.hpp"

namespace hmco::summary {

struct ScenarioSummary;

class WithinShare {
 public:
  explicit WithinShare(const hmco::Study& study);
  WithinShare(const WithinShare&) = delete;
  WithinShare& operator=(const WithinShare&) = delete;

  // The share of `runs` (finished runs of cell `cell`) within the optimum's band and its Wilson
  // interval at `confidence`; n = 0 (p, low, high NaN) when no optimum is known or no run is kept.
  // Not thread-safe (it reuses one frame).
  Share operator()(std::int32_t cell, const std::vector<const hmco::RunRecord*>& runs, double confidence);

 private:
  results::ResultFile frame_;     // the study's structure; the runs of the cell being judged
  toml::table root_;              // its resolved config
  CellConfig config_;
  const ScenarioSummary* scenario_ = nullptr;
  std::vector<ParamInfo> info_;
};

}  // namespace hmco::summary
