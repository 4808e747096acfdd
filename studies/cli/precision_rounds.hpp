#pragma once
// The precision rule of `hmco run` for a study with [study.precision] (engine/study.hpp): which
// runs to compute next and, at the end, what each cell got (analysis/results/precision_cells.hpp).
//
// Each cell gets batches of `batch` replicates, in replicate order; after a batch is complete the
// cell's metric (analysis/summary/within_share.hpp) over all its runs so far gets its 95 % Wilson
// interval, and the cell stops at the first batch whose interval's half-width (high − low)/2 is ≤
// half_width ("precision met") or when it has max_replicates runs ("max_replicates"). A cell whose
// metric has no data (no optimum known, or no kept run) runs to max_replicates.
//
// The decision depends only on the runs' records, which depend only on (config, seed, run index),
// so any thread or lane count, an interrupt and a resume from the journal (whose records are fed
// in before the first round) all give the same cells and the same file.
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "analysis/results/precision_cells.hpp"
#include "analysis/summary/within_share.hpp"
#include "engine/study.hpp"

namespace hmco::cli {

class PrecisionRounds {
 public:
  // The rule for cells [first_cell, end_cell) (a shard's, or all); the others get no runs.
  PrecisionRounds(const Study& study, std::int64_t first_cell, std::int64_t end_cell);

  // A finished run of one of its cells (from the engine's workers, the journal, or a shard file).
  // False (and nothing kept) if the run was added before. Thread-safe.
  bool add(const RunRecord& record);
  // Decides every cell whose batches so far are complete, then returns the runs (indices
  // cell · max_replicates + replicate) of each undecided cell's current batch that are not here
  // yet, ascending. Empty: every cell is decided. Not concurrent with add().
  std::vector<std::int64_t> next_runs();
  // The runs the decided cells hold (the runs the result file holds).
  std::int64_t runs_kept() const;
  // Each cell's outcome; every cell must be decided (next_runs() returned empty).
  const results::PrecisionCells& outcome() const { return cells_; }

 private:
  struct Cell {
    // By replicate, as they arrive (null: not yet), holding what the metric reads: status,
    // n_updates, θ_final and the per-run outputs (no traces); dropped once the cell is decided.
    std::vector<std::unique_ptr<RunRecord>> runs;
    std::int64_t batches = 0;                      // complete batches judged not precise enough
    bool decided = false;
  };
  bool batch_complete(const Cell& c, std::int64_t end) const;
  void judge(std::int32_t cell, std::int64_t end);  // one complete batch ending at replicate `end`

  const Study& study_;
  std::int64_t first_cell_, end_cell_;
  std::vector<OutputColumn> outputs_;  // the study's scenario outputs: only the per-run ones are kept
  std::vector<Cell> state_;
  results::PrecisionCells cells_;
  summary::WithinShare metric_;
  std::mutex mutex_;
};

}  // namespace hmco::cli
