#include "analysis/results/run_buffer.hpp"

#include <algorithm>

namespace hmco::results {

RunBuffer::RunBuffer(std::int64_t runs, std::int64_t block_runs)
    : runs_(runs), block_runs_(std::max<std::int64_t>(block_runs, 1)), end_(runs) {}

std::string RunBuffer::range_problem(std::int64_t first, std::int64_t end) const {
  if (first >= 0 && end <= runs_ && first <= end && received_count_ == 0) return "";
  return "[" + std::to_string(first) + ", " + std::to_string(end) + ") must lie in [0, " + std::to_string(runs_) +
         "] and come before any write";
}

void RunBuffer::expect_runs(std::int64_t first, std::int64_t end) {
  first_ = first;
  end_ = end;
}

std::string RunBuffer::problem(std::int64_t run) const {
  if (run < first_ || run >= end_)
    return "run " + std::to_string(run) + ": outside the runs [" + std::to_string(first_) + ", " +
           std::to_string(end_) + ") this file holds";
  if (received(run)) return "run " + std::to_string(run) + ": written twice";
  return "";
}

bool RunBuffer::received(std::int64_t run) const {
  return run >= first_ && run < end_ && !received_.empty() && received_[static_cast<std::size_t>(run - first_)];
}

std::int64_t RunBuffer::first_missing() const {
  std::int64_t run = first_;
  while (run < end_ && received(run)) ++run;
  return run;
}

void RunBuffer::add(RunRecord&& record, const StretchSink& sink) {
  const std::int64_t run = record.spec.run;
  if (received_.empty()) received_.assign(static_cast<std::size_t>(end_ - first_), false);
  received_[static_cast<std::size_t>(run - first_)] = true;
  ++received_count_;
  kept_.emplace(run, std::move(record));
  // The block is complete when every run of it that this file holds has arrived.
  const std::int64_t lo = run / block_runs_ * block_runs_, hi = std::min(runs_, lo + block_runs_);
  for (std::int64_t i = std::max(lo, first_); i < std::min(hi, end_); ++i)
    if (!received_[static_cast<std::size_t>(i - first_)]) return;
  hand_out(lo, hi, sink);
}

void RunBuffer::drain(const StretchSink& sink) {
  if (!kept_.empty()) hand_out(kept_.begin()->first, kept_.rbegin()->first + 1, sink);
}

void RunBuffer::hand_out(std::int64_t lo, std::int64_t hi, const StretchSink& sink) {
  auto it = kept_.lower_bound(lo);
  while (it != kept_.end() && it->first < hi) {
    const auto begin = it;
    std::vector<const RunRecord*> stretch;
    for (std::int64_t next = it->first; it != kept_.end() && it->first == next && next < hi; ++it, ++next)
      stretch.push_back(&it->second);
    sink(begin->first, stretch);
    it = kept_.erase(begin, it);
  }
}

}  // namespace hmco::results
