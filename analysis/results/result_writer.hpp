#pragma once
// ResultWriter: builds one study's result file (schema.hpp) from finished RunRecords, in one pass.
//
// The file is written once and never modified afterwards: `hmco run` keeps its finished runs in the
// run journal (run_journal.hpp) while it computes and builds the result file from the journal at the
// end; `hmco merge` builds it from shard files. The writer creates `path` (which must not exist),
// takes the runs in any order — each is stored at its run index, so the file's data are the same
// whatever the order, thread or lane count — and buffers them until a whole chunk-sized block of
// consecutive runs is present (run_buffer.hpp), then writes it in one hyperslab per variable
// (result_layout.hpp): memory is O(out-of-order window + one block). finish() closes the file and
// stamps the whole-file checksum (file_checksum.hpp); the caller then publishes it under its final
// name (output_claim.hpp).
// A writer destroyed before finish() (an error) deletes its unfinished file — the file it created,
// by identity, never another found under that name: nothing half-written is ever left behind, and
// the journal still holds every run.
//
// Every chunked dataset carries HDF5's Fletcher-32 filter, so other tools (h5py, xarray, netCDF)
// detect a damaged data chunk as well; hmco's own readers check the whole-file checksum first.
//
// Single-threaded: libhdf5 is not thread-safe, so one thread owns the writer and makes every call.
// Errors throw std::runtime_error (std::system_error for injected faults, fault_injection.hpp)
// naming the file and the operation; a record inconsistent with the study throws
// std::invalid_argument.
#include <cstdint>
#include <memory>
#include <string>

#include "analysis/results/file_identity.hpp"
#include "analysis/results/precision_cells.hpp"
#include "analysis/results/run_metadata.hpp"
#include "engine/study.hpp"

namespace hmco::results {

class ResultWriter {
 public:
  // Creates `path` (it must not exist) with every dimension, variable and attribute, the per-cell,
  // per-parameter and per-agent variables filled in, every per-run variable at its fill value
  // (status −1 = pending).
  // A precision study (Study::precise()) needs `precision`, its cells' runs: the file then holds run
  // (cell, replicate) at cell_first[cell] + replicate (RecordShape::cell_first), and a record's
  // spec.run must be that index. nullptr for a fixed study.
  ResultWriter(const std::string& path, const hmco::Study& study, const RunMetadata& meta,
               const PrecisionCells* precision = nullptr);
  ~ResultWriter();  // before finish(): closes and deletes the unfinished file; never throws
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  // Accepts one finished run. Trace vectors hold `rows` rows (RunRecord's shapes); grad,
  // return_mean, loop_episodes, sigma and each scenario output may also be empty (stored as fill), episode_returns
  // may be shorter than the episode dimension (NaN-padded). A run given twice throws.
  void write(const hmco::RunRecord& record);
  void write(hmco::RunRecord&& record);
  // Writes the buffered runs, stores the final wall_seconds, env_steps, threads and lanes, closes
  // the file and stamps its checksum. Throws if runs are missing (the message says how many) or on
  // any I/O failure (the unfinished file is then deleted). The writer accepts nothing after finish().
  // With allow_missing (a snapshot of an unfinished study) missing runs stay pending (status −1).
  void finish(const RunMetadata& final_meta, bool allow_missing = false);

  // The file is complete with runs [first, end) only (a shard of the study, `hmco run --shard`);
  // finish() then requires exactly those. Call before the first write.
  void expect_runs(std::int64_t first, std::int64_t end);

  std::int64_t runs_received() const;  // runs handed to write()
  bool received(std::int64_t run) const;  // run handed to write()
  const std::string& path() const;
  const FileId& file_id() const;  // the file it created at path()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hmco::results
