#pragma once
// The size limits of a study, written once. Validation (engine/options.cpp, studies/config), the
// writers (the run journal and the result file, analysis/results) and every reader (the journal's,
// the result file's in C++ and analysis/python/hmco/io.py) read these numbers, so whatever a valid
// study produces, every reader accepts, and a file beyond them is refused by all of them alike.
// The Python package gets them from kLimits below: analysis/python/hmco/limits.py is generated from
// it (hmco._core.limits_module(); tests/python/test_limits.py fails when the file is stale).
//
// Engine-level and header-only: the engine, the config layer and hmco_results all include it, and it
// needs nothing but the standard library.
#include <cstdint>
#include <span>
#include <string_view>

namespace hmco::limits {

// ---- the shape of a study (the result file's dimension lengths) ----
inline constexpr std::int64_t kMaxCells = 1'000'000;           // sweep cells (the `cell` dimension)
inline constexpr std::int64_t kMaxReplicates = 10'000'000;     // study.replicates, study.precision.max_replicates
inline constexpr std::int64_t kMaxRuns = 1'000'000'000'000;    // cells × study.replicates (the `run` dimension)
inline constexpr std::int64_t kMaxUpdates = 100'000;           // learning.max_updates
inline constexpr std::int64_t kMaxParams = 4096;               // learned parameters of a cell, all agents (`param`)
// Every agent learns at least one parameter, so kMaxParams bounds the agents as well; stated on its
// own so that the messages name the agents.
inline constexpr std::int64_t kMaxAgents = kMaxParams;         // [[agents]] tables (the `agent` dimension)
// Trace rows (the `update` dimension): 1 + max_updates × agents without learning.sync (each agent's
// update is its own row, analysis/results/FORMAT.md §3). Derived: validating max_updates and the
// agents keeps it.
inline constexpr std::int64_t kMaxTraceRows = 1 + kMaxUpdates * kMaxAgents;
inline constexpr std::int64_t kMaxEpisodes = 1'000'000'000'000;  // learning.max_episodes (the `episode` dimension)
inline constexpr std::int64_t kMaxSweepAxes = 64;              // [sweep] axes

// ---- names and texts ----
inline constexpr std::int64_t kMaxNameLength = 100;            // study.name and agent names [bytes]
// Every TOML text (a study file, one --set, the resolved config a journal or result file stores) and
// every other text the journal and the result file store (the command line) [bytes].
inline constexpr std::int64_t kMaxTextBytes = std::int64_t{16} << 20;  // 16 MiB
inline constexpr std::int64_t kMaxKeyParts = 16;               // dotted parts of one TOML key
inline constexpr std::int64_t kMaxNesting = 16;                // TOML arrays / inline tables inside each other

// One limit as the messages, the docs and the Python package name it.
struct Limit {
  std::string_view name;       // "runs"; Python: hmco.limits.MAX_RUNS
  std::int64_t max;
  std::string_view dimension;  // the result file's dimension whose length it bounds, or ""
  std::string_view meaning;
};

inline constexpr Limit kLimits[] = {
    {"cells", kMaxCells, "cell", "sweep cells of a study"},
    {"replicates", kMaxReplicates, "", "study.replicates and study.precision.max_replicates"},
    {"runs", kMaxRuns, "run", "runs of a study, cells x study.replicates"},
    {"updates", kMaxUpdates, "", "learning.max_updates"},
    {"params", kMaxParams, "param", "learned parameters of a cell, all agents together"},
    {"agents", kMaxAgents, "agent", "[[agents]] of a study"},
    {"trace_rows", kMaxTraceRows, "update", "trace rows, 1 + max_updates x agents"},
    {"episodes", kMaxEpisodes, "episode", "learning.max_episodes, and episodes recorded per run"},
    {"sweep_axes", kMaxSweepAxes, "", "[sweep] axes of a study"},
    {"name_length", kMaxNameLength, "", "bytes of study.name and of an agent name"},
    {"text_bytes", kMaxTextBytes, "", "bytes of a TOML text (study file, --set, stored config) or a stored command line"},
    {"key_parts", kMaxKeyParts, "", "dotted parts of one TOML key"},
    {"nesting", kMaxNesting, "", "TOML arrays / inline tables nested inside each other"},
};

constexpr std::span<const Limit> all() { return kLimits; }

// The limit on the length of result-file dimension `dimension` ("run", "update", ...); 0 if none.
constexpr std::int64_t dimension_max(std::string_view dimension) {
  for (const Limit& l : kLimits)
    if (l.dimension == dimension) return l.max;
  return 0;
}

}  // namespace hmco::limits
