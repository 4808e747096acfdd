#pragma once
// The runs of a finished result file as RunRecords, read block by block (`hmco merge` joins shard
// files this way without holding a whole shard in memory). The file is checked as read_results
// checks it — whole-file checksum, shapes, element types, every run's values — and anything that
// does not check out is a FormatError: a merge never copies a damaged or impossible run.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/scenarios/run_output.hpp"
#include "engine/study.hpp"

namespace hmco::results {

struct ResultInfo {
  int schema_version = 0;           // hmco_schema_version
  std::string version;              // hmco_version of the program that started the file
  std::string config_toml;          // the resolved study config it was started with
  std::int64_t runs = 0, updates = 0, params = 0, agents = 0, episodes = 0;  // dimension lengths
  double wall_seconds = 0;          // wall time spent on it so far [s] (stored when interrupted)
  std::int64_t env_steps = 0;       // env steps simulated so far (stored when interrupted)
  std::vector<std::string> param_names, param_units;  // (params): a plugin's layout when it is not loaded
  std::vector<hmco::OutputColumn> outputs;            // its scenario outputs, as the file describes them
};

// Throws FormatError (result_reader.hpp) if `path` is not an intact hmco result file of this schema
// version (missing, damaged, not HDF5, root attributes missing or mistyped, another schema).
ResultInfo inspect_result(const std::string& path);

struct RecordsReport {
  std::int64_t runs_done = 0;       // finished runs handed to the sink
  std::int64_t env_steps = 0;       // Σ n_steps over them
};

// Hands every finished run of `path` to `sink` as a RunRecord whose traces have rows = the file's
// `update` length with the stored NaN / −1 padding, so writing it back with ResultWriter reproduces
// the stored values bit for bit. Runs arrive in increasing run order. spec is the study's
// (hmco::Study::run_spec): in a precision study's ragged file (FORMAT.md §4.4) the run of (cell,
// replicate) is cell · max_replicates + replicate, as in its journal. Throws FormatError if the file
// does not check out or its dimensions do not match `study`; exceptions from `sink` pass through.
RecordsReport for_each_record(const std::string& path, const hmco::Study& study,
                              const std::function<void(hmco::RunRecord&&)>& sink);

}  // namespace hmco::results
