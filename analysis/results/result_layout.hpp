#pragma once
// The HDF5 side of writing a result file (FORMAT.md): creating the file with the schema's whole
// layout — dimension scales, the per-parameter, per-agent and per-cell variables filled in, every
// per-run variable at its fill value, the root attributes — and writing stretches of consecutive
// runs into it, one hyperslab per per-run variable (the columns of run_columns.hpp). Which runs go
// out when is the writer's business (result_writer.hpp, run_buffer.hpp); so is the error policy.
// Internal to hmco_results (includes <hdf5.h>); single-threaded, as libhdf5 is.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/results/h5_handle.hpp"
#include "analysis/results/file_identity.hpp"
#include "analysis/results/precision_cells.hpp"
#include "analysis/results/run_metadata.hpp"
#include "analysis/results/schema.hpp"
#include "engine/scenarios/run_output.hpp"
#include "engine/study.hpp"

namespace hmco::results {

class ResultLayout {
 public:
  // Throws std::invalid_argument (nothing created) if the study cannot be stored in the schema;
  // else creates `path` exclusively (never truncating or following an existing file) with the whole
  // layout, and sets `*created` to the file it created. HDF5 and I/O failures throw
  // std::runtime_error; the file `*created` may then exist (the caller deletes it, and only it).
  // A precision study's file (FORMAT.md §4.4) needs `precision` (its cells' runs); nullptr otherwise.
  ResultLayout(const std::string& path, const hmco::Study& study, const RunMetadata& meta,
               const PrecisionCells* precision, FileId* created);
  ResultLayout(const ResultLayout&) = delete;
  ResultLayout& operator=(const ResultLayout&) = delete;

  std::int64_t runs() const { return static_cast<std::int64_t>(length(Dim::kRun)); }
  // Runs per chunk along `run`: a block of this many runs written at once fills whole chunks.
  std::int64_t block_runs() const { return block_runs_; }

  // Writes the runs first, first + 1, … (records in run order) into every per-run variable, `status`
  // last: in a file read back it marks which runs are present. Each record must pass record_check.
  void write_runs(std::int64_t first, const std::vector<const hmco::RunRecord*>& records);
  // The root attributes only known at the end: threads, lanes, wall_seconds, env_steps.
  void write_final_attributes(const RunMetadata& meta);
  void close();          // flush and close; throws on failure (a full disk)
  void close_quietly();  // on error paths: release everything, ignore failures

 private:
  hsize_t length(Dim d) const { return lengths_[static_cast<std::size_t>(d)]; }
  std::string where(std::string_view object = {}) const;
  void create_file(FileId* created);
  void create_dimensions();
  void attach(hid_t dataset, const std::string& name, int rank, const Dim* dims);
  H5Handle create_string_variable(const std::string& name, Dim dim, const std::vector<std::string>& values);
  void create_static_variables(const hmco::Study& study);
  void create_precision_variables(const PrecisionCells& precision);  // the cell variables of §4.4
  void create_run_variables();
  void create_output_variables();  // the study's scenario outputs (engine/scenarios/run_output.hpp)
  void write_root_attributes(const hmco::Study& study, const RunMetadata& meta);
  template <class T>
  void create_cell_variable(std::string_view name, hid_t file_type, const std::vector<T>& values,
                            const std::string& long_name);
  template <class T, class FillRow>
  void write_rows(RunVar id, std::int64_t first, const std::vector<const hmco::RunRecord*>& records, FillRow fill_row);
  void write_columns(std::int64_t first, const std::vector<const hmco::RunRecord*>& records, bool status);

  std::string path_;
  std::array<hsize_t, kNumDims> lengths_{};           // by Dim; episode 0 = no episode dimension
  std::int64_t block_runs_ = 1;
  H5Handle file_;
  std::array<H5Handle, kNumDims> scales_;             // dimension-scale datasets by Dim
  std::array<H5Handle, kNumRunVars> vars_;   // per-run datasets by RunVar
  std::vector<hmco::OutputColumn> outputs_;  // the study's scenario outputs, in order
  std::vector<H5Handle> output_vars_;        // their datasets
};

}  // namespace hmco::results
