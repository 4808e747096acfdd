#include "studies/cli/precision_rounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hmco::cli {

PrecisionRounds::PrecisionRounds(const Study& study, std::int64_t first_cell, std::int64_t end_cell)
    : study_(study), first_cell_(first_cell), end_cell_(end_cell), outputs_(study_output_columns(study)),
      metric_(study) {
  const std::size_t n = study.cells.size();
  state_.resize(n);
  cells_.replicates.assign(n, 0);
  cells_.stop.assign(n, results::StopReason::kNone);
  cells_.estimate.assign(n, std::numeric_limits<double>::quiet_NaN());
  cells_.half_width.assign(n, std::numeric_limits<double>::quiet_NaN());
}

bool PrecisionRounds::add(const RunRecord& record) {
  if (record.spec.cell < first_cell_ || record.spec.cell >= end_cell_)
    throw std::logic_error("PrecisionRounds: run of cell " + std::to_string(record.spec.cell) + " outside its cells");
  // Only what the metric reads (within_share.hpp): the traces are not kept.
  auto kept = std::make_unique<RunRecord>();
  kept->spec = record.spec;
  kept->status = record.status;
  kept->n_updates = record.n_updates;
  kept->theta_final = record.theta_final;
  kept->outputs.resize(record.outputs.size());
  for (std::size_t o = 0; o < record.outputs.size(); ++o)
    if (o < outputs_.size() && !outputs_[o].per_update) kept->outputs[o] = record.outputs[o];
  const std::lock_guard lock(mutex_);
  Cell& c = state_.at(static_cast<std::size_t>(record.spec.cell));
  if (c.runs.empty()) c.runs.resize(static_cast<std::size_t>(study_.precision_max_replicates));
  std::unique_ptr<RunRecord>& slot = c.runs.at(static_cast<std::size_t>(record.spec.replicate));
  if (slot) return false;
  slot = std::move(kept);
  return true;
}

bool PrecisionRounds::batch_complete(const Cell& c, std::int64_t end) const {
  if (c.runs.empty()) return false;
  for (std::int64_t r = c.batches * study_.precision_batch; r < end; ++r)
    if (!c.runs[static_cast<std::size_t>(r)]) return false;
  return true;
}

void PrecisionRounds::judge(std::int32_t cell, std::int64_t end) {
  Cell& c = state_[static_cast<std::size_t>(cell)];
  std::vector<const RunRecord*> runs;
  for (std::int64_t r = 0; r < end; ++r) runs.push_back(c.runs[static_cast<std::size_t>(r)].get());
  const summary::Share share = metric_(cell, runs, kPrecisionConfidence);
  const double half = share.n > 0 ? (share.high - share.low) / 2 : std::numeric_limits<double>::quiet_NaN();
  const bool met = share.n > 0 && half <= study_.precision_half_width;
  ++c.batches;
  if (!met && end < study_.precision_max_replicates) return;
  c.decided = true;
  const auto i = static_cast<std::size_t>(cell);
  cells_.replicates[i] = end;
  cells_.stop[i] = met ? results::StopReason::kPrecisionMet : results::StopReason::kMaxReplicates;
  cells_.estimate[i] = share.n > 0 ? share.p : std::numeric_limits<double>::quiet_NaN();
  cells_.half_width[i] = half;
  c.runs.clear();  // a decided cell needs only its count: its runs are in the journal
  c.runs.shrink_to_fit();
}

std::vector<std::int64_t> PrecisionRounds::next_runs() {
  const std::lock_guard lock(mutex_);
  std::vector<std::int64_t> next;
  const std::int64_t max = study_.precision_max_replicates, batch = study_.precision_batch;
  for (auto i = static_cast<std::size_t>(first_cell_); i < static_cast<std::size_t>(end_cell_); ++i) {
    Cell& c = state_[i];
    while (!c.decided) {
      const std::int64_t end = std::min((c.batches + 1) * batch, max);
      if (!batch_complete(c, end)) {
        for (std::int64_t r = c.batches * batch; r < end; ++r)
          if (c.runs.empty() || !c.runs[static_cast<std::size_t>(r)])
            next.push_back(static_cast<std::int64_t>(i) * max + r);
        break;
      }
      judge(static_cast<std::int32_t>(i), end);
    }
  }
  return next;
}

std::int64_t PrecisionRounds::runs_kept() const {
  std::int64_t n = 0;
  for (std::int64_t r : cells_.replicates) n += r;
  return n;
}

}  // namespace hmco::cli
