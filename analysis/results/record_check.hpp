#pragma once
// One check of a RunRecord against the shape of the study it belongs to, shared by everything that
// accepts records from outside the engine: the result writer, the run journal's reader (records
// read back from disk) and merge. A record that passes can be written without any index, size or
// consistency surprise; one that fails is named with the run and the violated rule.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "analysis/results/precision_cells.hpp"
#include "analysis/results/schema.hpp"
#include "engine/scenarios/run_output.hpp"
#include "engine/study.hpp"

namespace hmco::results {

// The shapes a record must fit (the result file's dimension lengths).
struct RecordShape {
  std::int64_t runs = 0, replicates = 1;   // run index range and cell-major split
  std::int64_t updates = 0;                // trace rows available (max_updates + 1)
  std::int64_t params = 0, agents = 0;
  std::int64_t episodes = 0;               // episode_return length; 0 = not recorded
  std::vector<hmco::OutputColumn> outputs; // the scenario outputs (RunRecord::outputs), in order
  // A precision study's file (FORMAT.md §4.4): cell c holds runs [cell_first[c], cell_first[c + 1]),
  // replicate = run − cell_first[c], each cell at most `replicates` runs. Empty: cell-major with
  // `replicates` runs per cell.
  std::vector<std::int64_t> cell_first;
  std::int64_t cells() const {
    return cell_first.empty() ? (replicates > 0 ? runs / replicates : 0) : static_cast<std::int64_t>(cell_first.size()) - 1;
  }
  // The cell and replicate the file's run `run` (in [0, runs)) must hold.
  std::pair<std::int64_t, std::int64_t> cell_replicate(std::int64_t run) const;
};
RecordShape record_shape(const hmco::Study& study);
// The shape of the result file of a precision study whose cells hold `precision`'s runs (ragged);
// record_shape(study) when `precision` is nullptr. The journal keeps record_shape(study)'s run
// indices (cell · max_replicates + replicate) either way.
RecordShape file_shape(const hmco::Study& study, const PrecisionCells* precision);

// "" if every length of `shape` lies within the study limits (engine/limits.hpp) — what a valid
// study can produce, so the writers write nothing and the readers accept nothing beyond it — and
// runs = cells × replicates splits evenly; else the first length outside, named with its range:
// "agents = 5000, allowed [1, 4096]". `cells` is runs / replicates.
std::string shape_problem(const RecordShape& shape);

// The values a record holds in per-run variable `v` (analysis/results/schema.hpp) when its trace has
// `rows` rows: the file's row length with `update` cut to `rows`; along `episode` it is the most the
// record may hold (a run that stopped early has fewer).
std::size_t record_length(const RunVariable& v, std::size_t rows, const RecordShape& shape);

// "" if `r` fits `shape` and is internally consistent (a finished status; 0 ≤ n_updates < updates;
// rows = n_updates + 1, or the padded full trace of a record read back from a file; every trace of
// the right size; θ finite in its rows and θ_final equal to the last row; counts ≥ 0); otherwise
// the first problem, e.g. "run 7: n_updates = 7 but the trace has 6 rows".
std::string record_problem(const hmco::RunRecord& r, const RecordShape& shape);

}  // namespace hmco::results
