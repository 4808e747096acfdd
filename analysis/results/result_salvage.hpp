#pragma once
// Resume support: what an interrupted result file (`OUT.h5.partial`) says about itself, and the
// finished runs that can still be read out of it.
//
// `hmco run --resume` never writes into an old `.partial` file: a process killed mid-write (or a
// disk that filled up) may have left it half-updated, and HDF5 1.10 offers no journal. Instead it
// reads the old file block by block and copies every run that is marked done (status ≠ −1) and
// whose data decode (every chunk is deflate-compressed, so zlib's checksum catches a torn chunk)
// into a fresh `.partial`; unreadable runs are simply computed again. Because a run's result
// depends only on (config, seed, run index), the resumed file equals an uninterrupted run.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/study.hpp"

namespace hmco::results {

struct PartialInfo {
  int schema_version = 0;           // hmco_schema_version
  std::string version;              // hmco_version of the program that started the file
  std::string config_toml;          // the resolved study config it was started with
  std::int64_t runs = 0, updates = 0, params = 0, agents = 0, episodes = 0;  // dimension lengths
  double wall_seconds = 0;          // wall time spent on it so far [s] (stored when interrupted)
  std::int64_t env_steps = 0;       // env steps simulated so far (stored when interrupted)
};

// Throws FormatError (result_reader.hpp) if `path` is not an hmco result file of this schema
// version (missing, not HDF5, unreadable superblock or root attributes, another schema).
PartialInfo inspect_partial(const std::string& path);

struct SalvageReport {
  std::int64_t runs_done = 0;       // finished runs read back and handed to the sink
  std::int64_t runs_unreadable = 0; // runs in blocks that could not be decoded (to be recomputed)
  std::int64_t env_steps = 0;       // Σ n_steps over runs_done
  std::vector<std::string> problems;  // one line per unreadable block
};

// Hands every readable finished run of `path` to `sink` as a RunRecord whose traces have
// rows = the file's `update` length with the stored NaN / −1 padding, so writing it back with
// ResultWriter reproduces the stored values bit for bit. Runs arrive in increasing run order.
// Throws FormatError if the file's dimensions do not match `study`; exceptions from `sink` pass through.
SalvageReport salvage_runs(const std::string& path, const hmco::Study& study,
                           const std::function<void(hmco::RunRecord&&)>& sink);

}  // namespace hmco::results
