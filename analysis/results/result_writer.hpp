#pragma once
// ResultWriter: builds one study's result file (schema.hpp) from finished RunRecords.
//
// The file is created as `final_path + ".partial"` and renamed to `final_path` by finish() once
// every run of the study is in it; a writer destroyed before finish() (error, interrupt) leaves the
// `.partial` file with every run handed to it so far. Runs may arrive in any order: each is stored
// at its run index, so the file's data are the same whatever the order, thread or lane count.
// Records are buffered until a whole chunk-sized block of consecutive runs is present and then
// written in one hyperslab per variable, so memory is O(out-of-order window + one block).
//
// Checkpointing (CheckpointPolicy, used by `hmco run`): instead of writing blocks as they complete,
// the writer keeps finished runs in memory and writes them all at a checkpoint — every
// `checkpoint_runs` runs, at least every `checkpoint_seconds` (checked on write() and on
// checkpoint_if_due()), on flush() and finish(). A checkpoint writes every variable of its runs,
// H5Fflush-es, then writes their `status` and H5Fflush-es again: status ≠ −1 is the per-run "done"
// marker, and it reaches the disk only after the run's data. Between checkpoints the file on disk
// is not touched, so a killed process leaves the state of the last checkpoint; `hmco run --resume`
// copies what is readable out of it (result_salvage.hpp) rather than trusting it blindly.
//
// Test-only fault injection: with the environment variable HMCO_TEST_FAIL_WRITE_AFTER=N set, a
// checkpoint that would bring the runs written past N fails as if the disk were full (ENOSPC),
// before touching the file. Never set it outside tests.
//
// Single-threaded: libhdf5 is not thread-safe, so one thread (the CLI's writer thread) owns the
// writer and makes every call. Errors throw std::runtime_error naming the file and the operation;
// a record inconsistent with the study throws std::invalid_argument.
#include <cstdint>
#include <memory>
#include <string>

#include "analysis/results/run_metadata.hpp"
#include "engine/study.hpp"

namespace hmco::results {

// When finished runs go to disk (see above). Both 0 = the block-at-a-time behaviour.
struct CheckpointPolicy {
  double checkpoint_seconds = 0;      // write + flush buffered runs at least this often [s]; 0 = no time trigger
  std::int64_t checkpoint_runs = 0;   // ... and whenever this many runs are buffered; 0 = no count trigger
};

class ResultWriter {
 public:
  // Creates (truncates) final_path + ".partial" with every dimension, variable and attribute, the
  // per-cell, per-parameter and per-agent variables filled in, every per-run variable at its fill
  // value (status −1 = pending).
  ResultWriter(const std::string& final_path, const hmco::Study& study, const RunMetadata& meta);
  // Same, with checkpointing (a policy with both fields 0 behaves like the constructor above).
  ResultWriter(const std::string& final_path, const hmco::Study& study, const RunMetadata& meta,
               const CheckpointPolicy& checkpoints);
  ~ResultWriter();  // closes the file (flushing buffered runs); never throws, never renames
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  // Accepts one finished run. Trace vectors hold `rows` rows (RunRecord's shapes); grad,
  // return_mean, loop_episodes, sigma and zeta may also be empty (stored as fill), episode_returns
  // may be shorter than the episode dimension (NaN-padded). A run given twice throws.
  void write(const hmco::RunRecord& record);
  void write(hmco::RunRecord&& record);
  // Writes every buffered run now (gaps allowed) and flushes the file to disk.
  void flush();
  // With a CheckpointPolicy: flush() if a checkpoint is due (time or run count); true if it wrote.
  // Cheap to call often (the CLI calls it whenever it waits for runs).
  bool checkpoint_if_due();
  // Stores threads, lanes, wall_seconds and env_steps so far in the file (an interrupted run keeps
  // them for --resume to continue from); written with the next flush.
  void write_progress(const RunMetadata& meta);
  // After a failed write the writer refuses further writes and, when destroyed, closes the file
  // without writing its buffer again (the disk may be full; --resume recomputes the lost runs).
  bool failed() const;
  // Flushes, stores the final wall_seconds, env_steps, threads and lanes, closes and renames the
  // file to final_path. Throws if runs are missing (the message says how many; the `.partial`
  // file is kept). The writer accepts nothing after finish().
  void finish(const RunMetadata& final_meta);

  // The file is complete with runs [first, end) only (a shard of the study, `hmco run --shard`);
  // finish() then requires exactly those. Call before the first write.
  void expect_runs(std::int64_t first, std::int64_t end);

  std::int64_t runs_received() const;  // runs handed to write()
  std::int64_t runs_written() const;   // runs whose data are in the file
  bool received(std::int64_t run) const;  // run handed to write()
  const std::string& partial_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hmco::results
