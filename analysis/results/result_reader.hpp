#pragma once
// read_results: load a result file (schema.hpp) into memory, checking it against the schema.
// Used by `hmco summarize`, `--resume` and the tests; Python reads the same file with xarray/h5py.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/results/precision_cells.hpp"
#include "analysis/results/record_check.hpp"
#include "analysis/results/run_metadata.hpp"
#include "engine/scenarios/run_output.hpp"
#include "engine/study.hpp"

namespace hmco::results {

// The file is not a readable hmco result file: damaged (checksum), not HDF5, no
// `hmco_schema_version`, another schema version, a variable missing or of the wrong shape or type,
// or a run whose values are impossible (an index out of range, a trace inconsistent with n_updates). The message names the path and the problem.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One sweep axis as stored: its value in every cell (not the axis' distinct values).
struct CellCoordinate {
  std::string variable;             // e.g. "twist_deg"
  std::string config_key;           // e.g. "scenario.twist_deg"
  bool numeric = true;
  std::vector<double> numbers;      // (cells) when numeric
  std::vector<std::string> labels;  // (cells) otherwise
};

// A [design]'s record in the file (FORMAT.md §4.3): root attributes and design_point (cells).
struct FileDesign {
  std::string method, factors;      // factors: variable names, space-separated
  std::int64_t samples = 0;
  std::uint64_t seed = 0;
  bool scramble = false;
  int levels = 0;                   // 0 without design_levels (not morris)
  std::vector<std::int32_t> point;  // (cells)
};

// A precision study's record (FORMAT.md §4.4): the rule (root attributes) and each cell's outcome.
struct FilePrecision {
  std::string metric;               // precision_metric, e.g. "share_within"
  double half_width = 0, confidence = 0;
  std::int64_t max_replicates = 0, batch = 0;
  PrecisionCells cells;             // cell_replicates, stop_reason, precision_estimate, precision_ci_half_width
};

struct ResultFile {
  std::string path;
  int schema_version = 0;
  // Dimension lengths; episodes = 0 when the file has no `episode` dimension.
  std::int64_t runs = 0, updates = 0, params = 0, cells = 0, agents = 0, episodes = 0;

  // Root attributes.
  RunMetadata meta;                 // version, git_commit, command_line, rng, threads, lanes, wall_seconds, env_steps
  std::string study_name, config_toml, streams, created_utc, conventions;
  std::uint64_t seed = 0;
  int replicates = 0;
  bool cells_correlated = false;

  std::vector<std::string> param_names, param_units;  // (params)
  std::vector<std::string> agent_names;               // (agents)
  std::vector<CellCoordinate> axes;                   // in the study's axis order
  std::optional<FileDesign> design;                   // only with a [design]
  // Only in a precision study's file: its runs are ragged, cell c holding runs
  // [cell_first[c], cell_first[c + 1]) with replicates 0, 1, … (cell and replicate say so per run).
  std::optional<FilePrecision> precision;
  // The scenario outputs (engine/scenarios/run_output.hpp) as the file describes them (root
  // attribute scenario_outputs, each variable's units and long_name), in order; the HDF5 dataset of
  // each (its name; in a schema-2 file the variable that held it, adopt_schema2_outputs).
  std::vector<hmco::OutputColumn> outputs;
  std::vector<std::string> output_datasets;

  // Per run (runs); status −1 (pending) = run not written.
  std::vector<std::int32_t> cell, replicate, n_updates, n_skipped_loops;
  std::vector<hmco::Status> status;
  std::vector<std::int64_t> n_episodes, n_steps;
  std::vector<double> theta_final;                    // (runs × params)
  // Per run and update, row-major, NaN (n_loop_episodes −1) after a run's last row.
  std::vector<double> theta, grad;                    // (runs × updates × params)
  std::vector<double> return_mean;                    // (runs × updates)
  std::vector<std::int32_t> n_loop_episodes;          // (runs × updates)
  std::vector<double> sigma;                          // (runs × updates × agents)
  std::vector<double> episode_return;                 // (runs × episodes), empty without episodes
  // Per output: (runs × updates) or (runs); NaN where a run lacks it; empty when not read (traces).
  std::vector<std::vector<double>> output_values;

  // The values of output `name`, or nullptr when the file has no such output (or it was not read).
  const std::vector<double>* output(std::string_view name) const {
    for (std::size_t i = 0; i < outputs.size(); ++i)
      if (outputs[i].name == name) return output_values[i].empty() ? nullptr : &output_values[i];
    return nullptr;
  }

  std::size_t trace_index(std::int64_t run, std::int64_t update) const {
    return static_cast<std::size_t>(run * updates + update);
  }
  double theta_at(std::int64_t run, std::int64_t update, std::int64_t param) const {
    return theta[trace_index(run, update) * static_cast<std::size_t>(params) + static_cast<std::size_t>(param)];
  }
  double grad_at(std::int64_t run, std::int64_t update, std::int64_t param) const {
    return grad[trace_index(run, update) * static_cast<std::size_t>(params) + static_cast<std::size_t>(param)];
  }
  double sigma_at(std::int64_t run, std::int64_t update, std::int64_t agent) const {
    return sigma[trace_index(run, update) * static_cast<std::size_t>(agents) + static_cast<std::size_t>(agent)];
  }
};

struct ReadOptions {
  bool traces = true;               // read theta, grad, return_mean, n_loop_episodes, sigma and the per-update outputs
  bool episodes = true;             // read episode_return (when present)
  bool runs = true;                 // check_results: false checks the structure alone, no run's values
                                    // (hmco.load checks them when they are read)
  bool verify_checksum = true;      // check the whole-file checksum first (file_checksum.hpp); off
                                    // only for tests and fuzzers that probe the structural checks
  std::int64_t max_bytes = -1;      // refuse (TooLargeError) a file whose per-run arrays need more
                                    // memory than this, before allocating them; −1 = no bound
};

// The file is valid but holding it in memory would need more than ReadOptions::max_bytes. A
// FormatError for the commands (exit 2: this file cannot be read here), and so carried whole out of
// a reader process (reader_process.hpp).
class TooLargeError : public FormatError {
 public:
  using FormatError::FormatError;
};

// The dimension lengths of a file as the record check sees them.
RecordShape shape_of(const ResultFile& file);
// Bytes of the per-run arrays read_results allocates for a file of `shape` (the dimension lengths)
// with `options` (saturating at INT64_MAX).
std::int64_t read_bytes(const RecordShape& shape, const ReadOptions& options);

// Throws FormatError (see above) or TooLargeError; other I/O failures throw std::runtime_error.
// libhdf5 parses the file in this process: call it for a file this process wrote, or inside a
// reader process (reader_process.hpp) for any other — a crafted file with a valid checksum can
// crash libhdf5.
ResultFile read_results(const std::string& path, const ReadOptions& options = {});
// The checks of read_results without holding the runs: they are read and checked a block at a time
// (memory bounded by the block, whatever the file's size; options.max_bytes is not used). The
// ResultFile returned has the structure (dimensions, attributes, names, axes, outputs) and no runs.
ResultFile check_results(const std::string& path, const ReadOptions& options = {});

// A schema-2 file stored its scenario's outputs in fixed variables (FORMAT.md §4a "Older files"),
// which the reader lists under those names (every registered RunOutput::schema2_name it has). This
// names them as the study's scenario declares them, with the declared units and long_name, and drops
// those the scenario does not declare. Nothing for a schema-3 file. Call it before check_matches_study.
void adopt_schema2_outputs(ResultFile& file, const hmco::Study& study);

}  // namespace hmco::results
