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
// Single-threaded: libhdf5 is not thread-safe, so one thread (the CLI's writer thread) owns the
// writer and makes every call. Errors throw std::runtime_error naming the file and the operation;
// a record inconsistent with the study throws std::invalid_argument.
#include <cstdint>
#include <memory>
#include <string>

#include "analysis/results/run_metadata.hpp"
#include "engine/study.hpp"

namespace hmco::results {

class ResultWriter {
 public:
  // Creates (truncates) final_path + ".partial" with every dimension, variable and attribute, the
  // per-cell, per-parameter and per-agent variables filled in, every per-run variable at its fill
  // value (status −1 = pending).
  ResultWriter(const std::string& final_path, const hmco::Study& study, const RunMetadata& meta);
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
  // Flushes, stores the final wall_seconds, env_steps, threads and lanes, closes and renames the
  // file to final_path. Throws if runs are missing (the message says how many; the `.partial`
  // file is kept). The writer accepts nothing after finish().
  void finish(const RunMetadata& final_meta);

  std::int64_t runs_received() const;  // runs handed to write()
  std::int64_t runs_written() const;   // runs whose data are in the file
  const std::string& partial_path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hmco::results
