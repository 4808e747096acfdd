#pragma once
// The result writer's buffer of finished runs, without HDF5. Runs arrive in any order (merge takes
// the shards in the order given, tests shuffle them); the file is written in blocks of
// `block_runs` consecutive runs — one chunk along `run` — so each block goes out once, whole, in one
// hyperslab per variable. The buffer keeps a run until every expected run of its block is there,
// then hands the block out in stretches of consecutive runs: memory is the out-of-order window plus
// one block. It also keeps the record of which runs arrived (duplicates, the runs a shard holds,
// what is missing at the end).
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "engine/study.hpp"

namespace hmco::results {

class RunBuffer {
 public:
  // Receives the records of the consecutive runs first, first + 1, … in run order.
  using StretchSink = std::function<void(std::int64_t first, const std::vector<const hmco::RunRecord*>& records)>;

  RunBuffer(std::int64_t runs, std::int64_t block_runs);

  // Only runs [first, end) are expected (a shard); range_problem(first, end) must be "".
  void expect_runs(std::int64_t first, std::int64_t end);
  // "" if expect_runs(first, end) is allowed: 0 ≤ first ≤ end ≤ runs and no run added yet.
  std::string range_problem(std::int64_t first, std::int64_t end) const;

  // "" if `run` may be added: expected and not added before; else the problem, e.g. "run 7: written twice".
  std::string problem(std::int64_t run) const;
  // Keeps `record` (its run must have no problem()). If that completes the record's block, hands the
  // block's runs to `sink` and drops them. The run counts as received even if `sink` throws.
  void add(hmco::RunRecord&& record, const StretchSink& sink);
  // Hands every kept run to `sink` (the stretches end at gaps), then drops them.
  void drain(const StretchSink& sink);

  std::int64_t received_count() const { return received_count_; }
  bool received(std::int64_t run) const;
  std::int64_t missing_count() const { return (end_ - first_) - received_count_; }
  std::int64_t first_missing() const;  // the lowest expected run not received (end if none)

 private:
  void hand_out(std::int64_t lo, std::int64_t hi, const StretchSink& sink);  // the kept runs of [lo, hi)

  std::int64_t runs_, block_runs_, first_ = 0, end_;
  // A bit per expected run, [first_, end_): a shard of a huge study costs its own runs only. Made at
  // the first add, once the range is known.
  std::vector<bool> received_;
  std::int64_t received_count_ = 0;
  std::map<std::int64_t, hmco::RunRecord> kept_;   // received, not yet handed out
};

}  // namespace hmco::results
