#pragma once
// The `hmco` subcommands. Each returns the process exit code: 0 ok, 1 runtime failure,
// 2 bad usage or config, 130 interrupted (DESIGN.md "Command line").
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/sensitivity/sobol_indices.hpp"

namespace hmco::cli {

constexpr int kExitOk = 0, kExitFailure = 1, kExitUsage = 2, kExitInterrupted = 130;

// Bounds of the engine options of hmco run and hmco.run (far above what helps; they exist so that
// no number overflows).
inline constexpr std::int64_t kMaxThreads = 1024;
inline constexpr std::int64_t kMaxLanes = std::int64_t{1} << 20;
inline constexpr double kMaxCheckpointSeconds = 1e6;
inline constexpr std::int64_t kMaxCheckpointRuns = 1000000000000;  // 1e12

struct RunArgs {
  std::string study_path;
  std::optional<std::string> output;  // none: <study name>.h5 in the working directory
  std::string output_option = "-o";   // how refusals name the output (hmco.run: "out=")
  std::vector<std::string> overrides;  // --set key=value
  int threads = 0;                  // 0 = all hardware threads
  int lanes = 0;                    // 0 = engine default
  std::int64_t seed = -1;           // −1 = the study's own
  std::string shard;                // "I/N": compute runs [I·R/N, (I+1)·R/N) only; empty = all
  bool overwrite = false;
  bool resume = false;              // continue OUT.h5.partial, skipping finished runs
  double checkpoint_seconds = 5.0;  // flush finished runs to the .partial file at least this often
  std::int64_t checkpoint_runs = 1000;  // ... and at least every this many runs
  bool quiet = false;
  bool ignore_resource_limits = false;  // run even if the memory/disk bound exceeds what is available
  std::string command_line;
  std::vector<std::string> plugins;  // --plugin paths, for the resume hint (plugins.hpp)
  // For a run started from Python (studies/python): the study as TOML text instead of the file
  // study_path (which then only names it in messages), the way to resume shown instead of the
  // `hmco run ... --resume` command, and where messages go instead of stderr.
  std::string study_text;
  std::string resume_hint;
  std::function<void(const std::string&)> report;
};

struct SimulateArgs {
  std::string study_path;
  std::vector<std::string> overrides;  // --set key=value
  std::vector<std::string> params;  // --param NAME=VALUE (NAME = "kd" or "machine.kd")
  int cell = 0;                     // which cell of the study's sweep
  int steps = 0;                    // 0 = the study's horizon
  double angle0 = 0.0;              // start angle [rad] when angle0_set
  bool angle0_set = false;
  std::optional<std::string> output;  // .csv or .h5; none = CSV on stdout
  bool overwrite = false;           // replace an existing output (never the study file itself)
};

struct MergeArgs {
  std::string output;
  std::vector<std::string> inputs;  // shard files of one study
  bool overwrite = false;
  std::string command_line;
};

struct SensitivityArgs {
  std::string path;                 // result file with a design (analysis/sensitivity/README.md)
  std::string metric;               // analysis/sensitivity/cell_metric.hpp; empty = its default
  std::optional<std::string> csv;   // none = no CSV
  bool overwrite = false;
  int resamples = sensitivity::kDefaultResamples;        // bootstrap resamples
  std::uint64_t seed = sensitivity::kDefaultBootstrapSeed;  // bootstrap seed (Philox key)
};

int run_command(const RunArgs& args);
int merge_command(const MergeArgs& args);
int simulate_command(const SimulateArgs& args);
// `csv_path`: none = no CSV.
int summarize_command(const std::string& path, const std::optional<std::string>& csv_path, bool overwrite);
int sensitivity_command(const SensitivityArgs& args);
int plan_command(const std::string& study_path, const std::vector<std::string>& overrides);
int presets_command(const std::string& presets_dir);

}  // namespace hmco::cli
