#pragma once
// Upper bounds on the memory and disk one `hmco run` of a study needs, and what the machine has:
// `hmco plan` prints them and `hmco run` refuses (exit 2) a study that cannot fit, unless told
// otherwise. Configs that pass validation can still exhaust a machine — rbf_grid = 32 with
// max_updates = 100000 reserves 1.6 GB of trace per lane; record.episodes with a huge max_episodes,
// or a 10^7-replicate grid, makes files that fill the disk — and without this they fail hours in
// (std::bad_alloc, ENOSPC) instead of before any run.
//
// Every term is read off the code that allocates or writes (resource_bounds.cpp says where), never
// guessed from a measurement; allowances are named constants with their reason. Arithmetic
// saturates at kUnboundedBytes (INT64_MAX, "more than 8 EiB").
#include <cstdint>
#include <string>

#include "engine/scenarios/lane_state.hpp"
#include "engine/scenarios/run_output.hpp"
#include "engine/study.hpp"

namespace hmco::cli {

inline constexpr std::int64_t kUnboundedBytes = INT64_MAX;

// Records the RecordQueue between the engine and the writer holds at most (run_command.cpp builds
// it with this capacity). A queued record keeps the capacity the engine reserved for its traces.
inline constexpr std::int64_t kRecordQueueCapacity = 4096;

struct ResourceBounds {
  // Resolved as run_study does (engine/runner.cpp): 0 threads = all hardware threads, 0 lanes =
  // default_lanes_per_thread per thread, never more lanes than runs, one block of lanes per thread.
  int threads = 0;
  int lanes = 0;
  int blocks = 0;

  // Memory [bytes]: memory_bytes = engine_bytes + queue_bytes + writer_bytes.
  std::int64_t memory_bytes = 0;
  std::int64_t engine_bytes = 0;        // lanes·engine_lane_bytes + blocks·engine_block_bytes + threads·thread_bytes
  std::int64_t engine_lane_bytes = 0;   // one lane: its SoA state and the record it fills
  std::int64_t engine_block_bytes = 0;  // one block: per-block allocations and scratch
  std::int64_t thread_bytes = 0;        // one worker thread: stack and scheduler
  std::int64_t record_bytes = 0;        // one RunRecord as the engine hands it over (reserved capacity)
  std::int64_t record_trace_bytes = 0;  // ... of which the trace vectors (θ, grad, ...)
  std::int64_t record_episode_bytes = 0;  // ... of which episode_returns (record.episodes)
  bool rbf_policy = false;              // an agent has the rbf family (P = n²): the hints name rbf_grid
  std::int64_t queue_records = 0;       // min(kRecordQueueCapacity, runs)
  std::int64_t queue_bytes = 0;         // queue_records records in flight from the engine to the writer
  std::int64_t writer_bytes = 0;        // writer thread: the record it holds, journal and result writers
                                        // (one chunk block of runs, buffers, libhdf5), per-run lists

  // Disk [bytes]: both files exist at the end (the journal is deleted only after the result file
  // is complete), so disk_bytes = journal_bytes + result_file_bytes.
  std::int64_t journal_record_bytes = 0;  // the largest journal record of one run
  std::int64_t journal_bytes = 0;       // OUT.h5.partial (analysis/results/run_journal.hpp)
  std::int64_t result_file_bytes = 0;   // OUT.h5 (analysis/results/schema.hpp, result_writer.cpp)
  std::int64_t disk_bytes = 0;
};

// The bounds of running `runs` runs of `study` (a shard's; −1 = every run) with `threads` worker
// threads and `lanes` lanes in total (0 = automatic, as hmco run --threads / --lanes). A shard is
// bounded by its own runs: its lanes, queue, journal, the writers' per-run lists and the chunks of
// its result file follow them; only what the file holds for the whole study — the dimension scales,
// the per-cell variables, the config — follows the study. A resume needs at most this.
ResourceBounds resource_bounds(const hmco::Study& study, int threads, int lanes, std::int64_t runs = -1);

// The heap a scenario's declaration (ScenarioRegistration::memory, engine/scenarios/lane_state.hpp)
// adds to the bound for one block of L lanes: L·per_lane + per_block, malloc overheads included.
struct ScenarioBound {
  std::int64_t per_lane = 0, per_block = 0;
};
ScenarioBound scenario_memory_bound(const hmco::ScenarioMemory& memory);

// Bytes of one run's record in the run journal: framing, fixed fields, one count per array and
// the arrays uncompressed, for `rows` trace rows, P params, A agents and `episodes` returns, plus
// the study's scenario outputs (study_output_columns: `rows` values per update, 1 per run).
std::int64_t journal_record_bytes(std::int64_t rows, std::int64_t params, std::int64_t agents,
                                  std::int64_t episodes, const std::vector<hmco::OutputColumn>& outputs = {});

// Memory this process may still allocate: MemAvailable (/proc/meminfo), lowered to the room left
// under a cgroup memory limit (v2 memory.max, or v1 memory.limit_in_bytes) of this process or an
// ancestor cgroup; −1 if unknown.
std::int64_t available_memory_bytes();
// Bytes an unprivileged process may still write in `directory` (statvfs f_bavail·f_frsize); −1 if
// unknown.
std::int64_t available_disk_bytes(const std::string& directory);

// "" if the bounds fit, else one sentence per resource saying what needs how much against what is
// available, and how to bring it down (or --ignore-resource-limits). An available size of −1
// (unknown) is not checked. Pure, so tests can give it any numbers.
std::string check_resources(const ResourceBounds& bounds, std::int64_t memory_available,
                            std::int64_t disk_available, const std::string& output_dir);

// The lines `hmco plan` prints: the bounds, what is available, and whether `hmco run` would
// refuse the study (memory/disk available −1 = unknown).
std::string resource_plan_text(const ResourceBounds& bounds, std::int64_t memory_available,
                               std::int64_t disk_available, const std::string& output_dir);

// "1.6 GiB", "22.1 GiB", "512 B"; kUnboundedBytes is "more than 8 EiB", a negative size "unknown".
std::string human_bytes(std::int64_t bytes);

// Parsers behind available_memory_bytes, separate for tests: MemAvailable of a /proc/meminfo text
// (−1 if absent), and the room left under the tightest memory limit of cgroup `path` and its
// ancestors inside the hierarchy mounted at `mount` (−1 if no level has a limit). `limit_file`,
// `usage_file` and `inactive_key` name the interface: "memory.max", "memory.current",
// "inactive_file" for v2; "memory.limit_in_bytes", "memory.usage_in_bytes", "total_inactive_file"
// for v1. Inactive file cache counts as room (the kernel reclaims it before failing).
std::int64_t meminfo_available_bytes(const std::string& meminfo_text);
std::int64_t cgroup_available_bytes(const std::string& mount, const std::string& path, const std::string& limit_file,
                                    const std::string& usage_file, const std::string& inactive_key);

}  // namespace hmco::cli
