#pragma once
// How a study was run: provenance and resources stored as root attributes of the result file.
// Given by the CLI to ResultWriter (at creation, and again at finish with the final numbers) and
// returned by read_results.
#include <cstdint>
#include <string>

namespace hmco::results {

struct RunMetadata {
  std::string version;              // hmco version (PROJECT_VERSION)
  std::string git_commit;           // commit the binary was built from
  std::string command_line;         // the argv that produced the file, space-joined
  std::string rng = "Philox4x32-10";  // counter-based generator of every run's stream (DESIGN.md)
  int threads = 0;                  // worker threads used
  int lanes = 0;                    // lanes in flight used
  double wall_seconds = 0;          // wall time of the whole study [s]
  std::int64_t env_steps = 0;       // environment steps simulated, all runs
  std::string shard;                // "I/N" when the file holds only shard I of N (root attribute `shard`)
};

}  // namespace hmco::results
