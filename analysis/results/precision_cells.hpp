#pragma once
// What the precision rule of a study with [study.precision] decided for each cell (engine/study.hpp;
// analysis/results/FORMAT.md §4.4): how many replicates it has and why it stopped, with the metric's
// value and CI half-width at the stop. The result file stores them over `cell`; its runs are ragged,
// cell-major, replicate 0 .. cell_replicates − 1 of each cell.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hmco::results {

// stop_reason's values; -1 in a shard file for a cell of another shard.
enum class StopReason : std::int8_t { kNone = -1, kPrecisionMet = 0, kMaxReplicates = 1 };
inline constexpr std::array<std::int8_t, 3> kStopReasonValues = {-1, 0, 1};
inline constexpr std::string_view kStopReasonMeanings = "none precision_met max_replicates";  // CF flag_meanings

struct PrecisionCells {
  std::vector<std::int64_t> replicates;  // per cell: its runs, replicates 0 .. n − 1
  std::vector<StopReason> stop;          // per cell
  std::vector<double> estimate;          // per cell: the metric over its runs (NaN: no data)
  std::vector<double> half_width;        // per cell: its CI's half-width (NaN: no data)

  // first[c] = the file's first run of cell c (prefix sums, C + 1 entries; first[C] = runs).
  std::vector<std::int64_t> first_runs() const {
    std::vector<std::int64_t> first(replicates.size() + 1, 0);
    for (std::size_t c = 0; c < replicates.size(); ++c) first[c + 1] = first[c] + replicates[c];
    return first;
  }
};

}  // namespace hmco::results
