// Memory and disk bounds of a study (resource_bounds.hpp). Each term names the code it is read
// from; where a library's own use cannot be read off this repository, a named allowance with its
// reason stands in. All sizes are int64 bytes and saturate at kUnboundedBytes.
#include "studies/cli/resource_bounds.hpp"

#include <sys/statvfs.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "analysis/results/schema.hpp"
#include "engine/lanes.hpp"
#include "engine/runner.hpp"
#include "engine/scenarios/registry.hpp"

namespace hmco::cli {
namespace {

using i64 = std::int64_t;

// ---- saturating arithmetic (every input ≥ 0) ----
i64 add(i64 a, i64 b) {
  i64 r;
  return __builtin_add_overflow(a, b, &r) ? kUnboundedBytes : r;
}
i64 mul(i64 a, i64 b) {
  i64 r;
  return __builtin_mul_overflow(a, b, &r) ? kUnboundedBytes : r;
}
i64 mul(i64 a, i64 b, i64 c) { return mul(mul(a, b), c); }
i64 ceil_div(i64 a, i64 b) { return a / b + (a % b != 0); }
i64 sz(std::size_t n) { return static_cast<i64>(n); }

// ---- the heap ----
// What a malloc of `bytes` costs at most: glibc adds an 8-byte chunk header and rounds to 16;
// Eigen's aligned allocation (32-byte alignment with AVX) adds up to 32 more, so ≤ 64 B; a block
// above glibc's mmap threshold (≥ 128 KiB) is rounded up to whole pages, < 4 KiB ≤ bytes/32.
constexpr i64 kMallocOverhead = 64;
i64 heap(i64 bytes) { return bytes <= 0 ? 0 : add(bytes, add(bytes / 32, kMallocOverhead)); }

// A vector grown by push_back from empty (episode_returns is never reserved): libstdc++ doubles the
// capacity from 1, so n values occupy bit_ceil(n) slots.
i64 grown_capacity(i64 n) { return n <= 0 ? 0 : static_cast<i64>(std::bit_ceil(static_cast<std::uint64_t>(n))); }

// Arrays with one value per lane, allocated once per block (engine/lanes.cpp, the scenarios'
// constructors): heap(n·b) ≤ n·(b + ⌈b/32⌉) + 64, so the lane pays b + ⌈b/32⌉, the block 64.
struct LaneArrays {
  i64 per_lane = 0, per_block = 0;
  void array(i64 bytes_per_lane, i64 count = 1) {
    if (bytes_per_lane <= 0) return;
    per_lane = add(per_lane, mul(count, add(bytes_per_lane, ceil_div(bytes_per_lane, 32))));
    per_block = add(per_block, mul(count, kMallocOverhead));
  }
};

// One worker thread: TBB reserves 4 MiB of stack per worker (oneTBB ThreadStackSize on 64-bit);
// the thread that enters the arena is a std::thread with glibc's default 8 MiB. Counted whole.
constexpr i64 kThreadBytes = i64{8} << 20;

// ---- the writers' allowances ----
// The run journal (analysis/results/run_journal.hpp). A run record is framed (24 B today: magic,
// kind, length, CRC, reserved) and starts with fixed fields (40 B today: run, status, counts, rows);
// the bound keeps the 32 + 64 B the journal's design allows, then its arrays (journal_record_bytes).
constexpr i64 kJournalFrameBytes = 32;
constexpr i64 kJournalFixedBytes = 64;
constexpr i64 kJournalCountBytes = 8;  // the u64 count before each array
// The header (≈ 1 KiB: magic, version, CRC, version/commit/shard strings, the shape) plus the
// command line, and the 48-byte progress records an interrupted run appends: 64 KiB, + config text.
constexpr i64 kJournalHeaderBytes = i64{64} << 10;

// libhdf5 while the result file is written (result_writer.cpp): a chunk cache of 4·kChunkBytes per
// open dataset (H5Pset_cache; the writer keeps the dimension scales and per-run variables open),
// the metadata cache (H5AC default maximum 32 MiB), its free lists (default global limits
// 1 + 4 + 16 + 16 MiB), and the filter pipeline of one chunk (input, shuffle, deflate output of
// ≤ compressBound, zlib's 256 KiB deflate state: 4 MiB).
constexpr i64 kHdf5MetadataCacheBytes = i64{32} << 20;
constexpr i64 kHdf5FreeListBytes = i64{37} << 20;
constexpr i64 kHdf5FilterBytes = i64{4} << 20;
constexpr i64 kScaleWriteValues = i64{1} << 16;  // result_writer.cpp kScaleWriteBlock: dimension scales written in pieces

// The result file beyond its chunks. Chunk index: HDF5 1.8-format files index chunks with a v1
// B-tree of K = 32 (nodes hold 32..64 entries, the root fewer); a full node of a rank-3 dataset is
// 24 + 65·40 + 64·8 = 3136 B, ≤ 98 B per chunk in the leaves plus < 4 B above: 256 B per chunk.
// Fletcher-32 adds its 4-byte checksum to every chunk.
constexpr i64 kChunkIndexBytes = 256;
constexpr i64 kFletcherBytes = 4;
// Per dataset: the object header (dataspace, type, fill value, layout, filters) and its attributes
// (long_name, units, _FillValue, DIMENSION_LIST, a scale's REFERENCE_LIST, flags): 8 KiB.
constexpr i64 kObjectHeaderBytes = i64{8} << 10;
// Per stored string: its 16-byte reference in the dataset, the 16-byte global-heap object header
// and 8-byte alignment (≤ 40 B, counted as 64); per string variable two 4 KiB heap collections.
constexpr i64 kStringBytes = 64;
constexpr i64 kStringVariableBytes = i64{8} << 10;
// Fixed: the 512-byte user block (file_checksum.hpp), superblock, root group, root attributes
// other than the config text (version, commit, the command line, counts): 1 MiB.
constexpr i64 kFileFixedBytes = i64{1} << 20;

// zlib's compressBound: what deflate may make of `n` incompressible bytes (HDF5's deflate filter
// allocates exactly this for its output).
i64 deflate_bound(i64 n) { return add(n, (n >> 12) + (n >> 14) + (n >> 25) + 13); }

// One chunked dataset of the result file: every chunk of the full chunk shape (edge chunks are
// stored whole, padded with fill) at most deflate_bound + Fletcher-32, plus its index entry and
// object header. Each chunk is stored once: the file is written once, in run order, from the
// journal (result_from_journal.hpp), and a dataset's chunk cache (4·kChunkBytes, chunks ≤
// kChunkBytes) keeps a chunk until all its runs are in, so no chunk is rewritten and moved.
// `stored_runs` ≥ 0: a per-run variable (dims[0] = run) of a shard file, of whose chunks along `run`
// only those holding its stored_runs consecutive runs are written (unwritten chunks take no space):
// at most ⌈stored_runs / c⌉ + 1 of them (the shard's ends may fall inside chunks).
i64 chunked_dataset_bytes(const std::vector<std::uint64_t>& dims, std::size_t element_bytes,
                          const std::vector<std::uint64_t>& chunk, i64 stored_runs = -1) {
  i64 chunks = 1, chunk_bytes = static_cast<i64>(element_bytes);
  for (std::size_t d = 0; d < dims.size(); ++d) {
    const i64 n = static_cast<i64>(std::max<std::uint64_t>(dims[d], 1)), c = static_cast<i64>(std::max<std::uint64_t>(chunk[d], 1));
    i64 along = ceil_div(n, c);
    if (d == 0 && stored_runs >= 0) along = std::min(along, add(ceil_div(stored_runs, c), 1));
    chunks = mul(chunks, along);
    chunk_bytes = mul(chunk_bytes, c);
  }
  const i64 per_chunk = add(deflate_bound(chunk_bytes), kFletcherBytes + kChunkIndexBytes);
  return add(mul(chunks, per_chunk), kObjectHeaderBytes);
}

// A 1-D dataset chunked like the dimension scales and string/axis variables: min(n, 2^16) values.
i64 scale_like_bytes(i64 n, std::size_t element_bytes) {
  const std::uint64_t len = static_cast<std::uint64_t>(std::max<i64>(n, 1));
  return chunked_dataset_bytes({len}, element_bytes, {std::min<std::uint64_t>(len, kScaleWriteValues)});
}

// A variable-length string variable: 16-byte references chunked like a scale, plus the strings.
i64 string_variable_bytes(const std::vector<std::string>& values) {
  i64 bytes = add(scale_like_bytes(sz(values.size()), 16), kStringVariableBytes);
  for (const std::string& s : values) bytes = add(bytes, add(sz(s.size()), kStringBytes));
  return bytes;
}


// ---- the engine (engine/lanes.cpp, engine/block_runner.cpp, engine/scenarios/, engine/update.cpp) ----
struct EngineTerms {
  i64 lane = 0, block = 0;
  i64 record_trace = 0, record_episodes = 0;
};

EngineTerms engine_terms(const Study& study) {
  const CellOptions& first = study.cells.front();  // shapes every block (make_lanes, make_scenario)
  const i64 params = study.num_params(), agents = study.num_agents();
  const i64 rows = study.max_trace_rows();         // BlockRunner::trace_rows_: every lane reserves this
  bool episodes = false, natural = false;
  for (const CellOptions& c : study.cells) {
    episodes = episodes || c.record_episodes;
    natural = natural || c.learning.update == UpdateRule::kNatural;
  }
  const i64 episode_rows = episodes ? study.max_episode_rows() : 0;
  constexpr i64 f64 = sizeof(double), i32 = sizeof(int), u8 = sizeof(std::uint8_t), u64 = sizeof(std::uint64_t);

  EngineTerms t;
  // The record a lane fills (BlockRunner::assign_next_run reserves the traces; finish_run assigns
  // theta_final; end_episode push_backs episode_returns). Moved to the sink with its capacity.
  t.record_trace = add(add(mul(2, heap(mul(rows, params, f64))),      // theta, grad (rows × P)
                           add(heap(mul(rows, f64)),                   // return_mean (rows)
                               heap(mul(rows, i32)))),                 // loop_episodes (rows)
                       add(heap(mul(rows, agents, f64)),               // sigma (rows × A)
                           heap(mul(params, f64))));                   // theta_final (P)
  // The scenario outputs (RunRecord::outputs, engine/scenarios/run_output.hpp): the list, and each
  // output's reserve (rows per update, 1 per run).
  const std::vector<OutputColumn> outputs = study_output_columns(study);
  const std::vector<RunOutput>& declared = find_scenario(first.scenario)->outputs;
  const i64 step_slots = step_output_slots(declared), n_outputs = sz(outputs.size());
  if (n_outputs > 0) t.record_trace = add(t.record_trace, heap(mul(n_outputs, sizeof(std::vector<double>))));
  for (const OutputColumn& c : outputs) t.record_trace = add(t.record_trace, heap(mul(c.per_update ? rows : 1, f64)));
  t.record_episodes = heap(mul(grown_capacity(episode_rows), f64));    // episode_returns

  LaneArrays soa;
  // Lanes (make_lanes): cell pointer, active, stream_id, run_steps, episode_steps, episode_return,
  // discount, gamma, horizon, thesis_return, reward, done, the step outputs, run_episodes, run_skipped, record.
  soa.array(sizeof(const CellOptions*));
  soa.array(u8, 2);                    // active, done
  soa.array(u64, 2);                   // stream_id, run_steps
  soa.array(i32, 3);                   // episode_steps, horizon, run_skipped
  soa.array(f64, 6);                   // episode_return, discount, gamma, thesis_return, reward, run_episodes
  if (step_slots > 0) soa.array(f64, step_slots);  // step_outputs
  soa.array(sizeof(RunRecord));        // record
  i64 block = heap(mul(agents, sizeof(AgentLanes)));  // Lanes::agents
  i64 max_h = 0;
  for (const AgentOptions& a : first.agents) {  // allocate_agent
    const i64 h = sz(a.init.size());
    max_h = std::max(max_h, h);
    soa.array(mul(h, f64), 7);         // theta, score, sum_z2g, sum_z2, sum_zg, sum_z, sum_z2g2 (lanes × H)
    if (natural) soa.array(mul(h, h, f64));  // sum_zzt (lanes × H²)
    soa.array(f64, 4);                 // sigma, sigma_sqrt, loop_return_sum, loop_length_sum
    if (step_slots > 0) soa.array(f64, step_slots);  // loop_output_sum
    soa.array(i32, 3);                 // loop_episodes, updates, calm_updates
    soa.array(sizeof(Status));         // status
    soa.array(u8);                     // loop_ready
  }
  // BlockRunner: ending_, ends_now_ (lanes); scratch reserved once per block.
  soa.array(i32);
  soa.array(u8);
  // BlockRunner's output bookkeeping: output_on_ (lanes × outputs), ready_output_sum_ (lanes × agents
  // × step slots); outputs_ and step_means_ once per block.
  if (n_outputs > 0) soa.array(mul(n_outputs, u8));
  if (step_slots > 0) soa.array(mul(agents, step_slots, f64));
  block = add(block, add(heap(mul(n_outputs, sizeof(void*))), heap(mul(step_slots, f64))));
  block = add(block, add(mul(2, heap(mul(agents, i32))), heap(mul(params, f64))));  // ended_, updated_, grad_scratch_
  // end_loop and update_step, one lane at a time: g, δ, next, the LDLT's matrix, transpositions and
  // temporary, the solve's result — at most 8 vectors of H and 4 H×H matrices (natural gradient).
  block = add(block, mul(8, heap(mul(max_h, f64))));
  if (natural) block = add(block, mul(4, heap(mul(max_h, max_h, f64))));
  // A lane's episode_returns reallocating keeps its old half alongside (one lane of a block at a time).
  block = add(block, heap(mul(grown_capacity(episode_rows) / 2, f64)));
  // BlockRunner::loop_rows_ (engine/policy/score_rows.hpp): the vector and one ScoreRows; its rows
  // are the scenario's (its ScenarioRegistration::memory counts them).
  block = add(block, heap(sizeof(std::vector<ScoreRows>) + sizeof(ScoreRows)));

  // The scenario object: what its registration declares (ScenarioRegistration::memory).
  const ScenarioRegistration* r = find_scenario(first.scenario);
  if (!r || !r->memory) throw std::invalid_argument("resource bounds: scenario kind " +
                                                    std::to_string(static_cast<int>(first.scenario)) +
                                                    " declares no memory (ScenarioRegistration::memory)");
  const ScenarioBound scenario = scenario_memory_bound(r->memory(first));
  t.lane = add(add(soa.per_lane, scenario.per_lane), add(t.record_trace, t.record_episodes));
  t.block = add(add(block, soa.per_block), scenario.per_block);
  return t;
}

// ---- the result file (analysis/results/schema.hpp, result_writer.cpp) ----
// `stored_runs`: the runs written into it (a shard's), the other runs' chunks are never allocated.
i64 result_file_bytes(const Study& study, bool episodes, i64 stored_runs) {
  using results::Dim;
  const std::uint64_t runs = static_cast<std::uint64_t>(std::max<i64>(study.num_runs(), 1));
  std::vector<std::uint64_t> length(results::kNumDims);
  length[static_cast<std::size_t>(Dim::kRun)] = runs;
  length[static_cast<std::size_t>(Dim::kUpdate)] = static_cast<std::uint64_t>(std::max(study.max_trace_rows(), 1));
  length[static_cast<std::size_t>(Dim::kParam)] = static_cast<std::uint64_t>(std::max(study.num_params(), 1));
  length[static_cast<std::size_t>(Dim::kCell)] = std::max<std::uint64_t>(study.cells.size(), 1);
  length[static_cast<std::size_t>(Dim::kAgent)] = static_cast<std::uint64_t>(std::max(study.num_agents(), 1));
  length[static_cast<std::size_t>(Dim::kEpisode)] =
      episodes ? static_cast<std::uint64_t>(std::max<i64>(study.max_episode_rows(), 1)) : 0;

  i64 bytes = add(kFileFixedBytes, sz(study.resolved_toml.size()));  // + the config_toml attribute
  for (int d = 0; d < results::kNumDims; ++d)                         // dimension scales, int64
    if (length[static_cast<std::size_t>(d)] > 0) bytes = add(bytes, scale_like_bytes(static_cast<i64>(length[static_cast<std::size_t>(d)]), 8));
  bytes = add(bytes, string_variable_bytes(study.param_names()));
  bytes = add(bytes, string_variable_bytes(study.param_units()));
  bytes = add(bytes, string_variable_bytes(study.agent_names()));
  for (std::size_t i = 0; i < study.axes.size(); ++i) {  // sweep-axis variables: one value per cell
    const SweepAxis& axis = study.axes[i];
    if (axis.numeric) {
      bytes = add(bytes, scale_like_bytes(sz(study.cells.size()), 8));
      continue;
    }
    std::vector<std::string> values;
    for (const std::vector<int>& index : study.cell_index)
      values.push_back(axis.labels.at(static_cast<std::size_t>(index.at(i))));
    bytes = add(bytes, string_variable_bytes(values));
  }
  if (study.design) bytes = add(bytes, scale_like_bytes(sz(study.cells.size()), 4));  // design_point, int32 (cell)

  // Per-run variables, chunked by results::chunk_shape.
  const auto shape_of = [&](const results::RunVariable& v) {
    std::vector<std::uint64_t> dims;
    for (int i = 0; i < v.rank; ++i) dims.push_back(length[static_cast<std::size_t>(v.dims[static_cast<std::size_t>(i)])]);
    return dims;
  };
  const auto add_variable = [&](const results::RunVariable& v) {
    const std::vector<std::uint64_t> dims = shape_of(v);
    const std::vector<std::uint64_t> chunk = results::chunk_shape(dims, results::element_bytes(v.element));
    bytes = add(bytes, chunked_dataset_bytes(dims, results::element_bytes(v.element), chunk, stored_runs));
  };
  for (const results::RunVariable& v : results::kRunVariables)
    if (v.id != results::RunVar::kEpisodeReturn || episodes) add_variable(v);
  for (const OutputColumn& c : study_output_columns(study)) {  // result_layout.cpp create_output_variables
    std::vector<std::uint64_t> dims{length[static_cast<std::size_t>(results::Dim::kRun)]};
    if (c.per_update) dims.push_back(length[static_cast<std::size_t>(results::Dim::kUpdate)]);
    bytes = add(bytes, chunked_dataset_bytes(dims, 8, results::chunk_shape(dims, 8), stored_runs));
  }
  return bytes;
}

// ---- formatting ----
std::string join_or(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i == 0 ? "" : i + 1 == items.size() ? " or " : ", ") + items[i];
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return {};
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The first number in a file ("max" or no number: −1).
i64 read_number(const std::string& path) {
  const std::string text = read_text(path);
  long long v = -1;
  return std::sscanf(text.c_str(), "%lld", &v) == 1 && v >= 0 ? v : -1;
}

// The value of `key` in a "key value" file such as memory.stat (−1 if absent).
i64 stat_value(const std::string& path, const std::string& key) {
  std::istringstream in(read_text(path));
  std::string k;
  long long v = 0;
  while (in >> k >> v)
    if (k == key) return v;
  return -1;
}

// Limits at or above this mean "no limit" (cgroup v1 reports PAGE_COUNTER_MAX·page ≈ 2^63).
constexpr i64 kNoLimit = i64{1} << 62;

}  // namespace

// Each allocation with its malloc overhead; an array's per-block bytes (a layout rounding the lanes
// up) are inside the same allocation.
ScenarioBound scenario_memory_bound(const ScenarioMemory& m) {
  LaneArrays arrays;
  i64 block = heap(m.block_bytes);
  for (std::int64_t bytes : m.block_allocations) block = add(block, heap(bytes));
  for (const LaneAllocation& a : m.lane_arrays) {
    arrays.array(a.lane_bytes);
    block = add(block, add(a.block_bytes, ceil_div(a.block_bytes, 32)));
  }
  return {arrays.per_lane, add(block, arrays.per_block)};
}

std::int64_t journal_record_bytes(std::int64_t rows, std::int64_t params, std::int64_t agents, std::int64_t episodes,
                                  const std::vector<OutputColumn>& outputs) {
  // Every per-run variable with inner dimensions is one array (u64 count + values, `update` cut to
  // `rows`), and so is every scenario output (run_journal.cpp encode_run).
  const auto inner = [&](const results::RunVariable& v) {
    i64 n = sz(results::element_bytes(v.element));
    for (int d = 1; d < v.rank; ++d) {
      switch (v.dims[static_cast<std::size_t>(d)]) {
        case results::Dim::kUpdate: n = mul(n, rows); break;
        case results::Dim::kParam: n = mul(n, params); break;
        case results::Dim::kAgent: n = mul(n, agents); break;
        case results::Dim::kEpisode: n = mul(n, episodes); break;
        case results::Dim::kRun:
        case results::Dim::kCell: break;  // never an inner dimension of a per-run variable
      }
    }
    return v.rank >= 2 ? add(kJournalCountBytes, n) : n;
  };
  i64 bytes = kJournalFrameBytes + kJournalFixedBytes;
  for (const results::RunVariable& v : results::kRunVariables)
    if (v.rank >= 2) bytes = add(bytes, inner(v));
  for (const OutputColumn& c : outputs) bytes = add(bytes, add(kJournalCountBytes, mul(c.per_update ? rows : 1, 8)));
  return bytes;
}

ResourceBounds resource_bounds(const Study& study, int threads, int lanes, std::int64_t shard_runs) {
  ResourceBounds b;
  // run_study (engine/runner.cpp): the same resolution, with the runs this process computes.
  b.threads = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
  const i64 wanted = lanes > 0 ? lanes : static_cast<i64>(default_lanes_per_thread(study)) * b.threads;
  const i64 runs = shard_runs >= 0 ? std::min(shard_runs, study.num_runs()) : study.num_runs();
  b.lanes = static_cast<int>(std::max<i64>(1, std::min<i64>(wanted, runs)));
  b.blocks = std::min(b.threads, b.lanes);
  if (study.cells.empty()) return b;

  bool episodes = false;
  for (const CellOptions& c : study.cells) episodes = episodes || c.record_episodes;
  for (const AgentOptions& a : study.cells.front().agents) b.rbf_policy = b.rbf_policy || a.policy == PolicyFamily::kRbf;
  const EngineTerms engine = engine_terms(study);
  b.engine_lane_bytes = engine.lane;
  b.engine_block_bytes = engine.block;
  b.thread_bytes = kThreadBytes;
  b.engine_bytes = add(add(mul(b.lanes, engine.lane), mul(b.blocks, engine.block)), mul(b.threads, kThreadBytes));
  b.record_trace_bytes = engine.record_trace;
  b.record_episode_bytes = engine.record_episodes;
  b.record_bytes = add(sz(sizeof(RunRecord)), add(engine.record_trace, engine.record_episodes));

  // The RecordQueue (record_queue.hpp) holds at most its capacity of records, never more than the
  // study has. A std::deque slot costs sizeof(RunRecord) plus < 64 B of node overhead and its map
  // pointer.
  constexpr i64 kDequeSlotBytes = 80;
  b.queue_records = std::min(kRecordQueueCapacity, runs);
  b.queue_bytes = mul(b.queue_records, add(b.record_bytes, kDequeSlotBytes));

  const i64 rows = study.max_trace_rows(), params = study.num_params(), agents = study.num_agents();
  const i64 episode_rows = episodes ? study.max_episode_rows() : 0;
  const std::vector<OutputColumn> outputs = study_output_columns(study);
  b.journal_record_bytes = journal_record_bytes(rows, params, agents, episode_rows, outputs);

  // Writers. The writer thread holds the record it popped; the journal encodes a record into one
  // buffer (run_journal.cpp encode_run) and reads one back the same way; the result writer buffers one block of ≤ kMaxRunsPerChunk consecutive
  // runs (std::map nodes: + 48 B and a malloc header each), stages one variable of a block padded
  // to the full update dimension (write_rows), writes the scales in pieces, and runs libhdf5.
  // Per run of the shard: run_command's list of runs to compute (i64), the writer's received bits, the
  // journal scan's records (run and offset, 2 × i64) and their copy sorted by run.
  constexpr i64 kMapNodeBytes = 48 + kMallocOverhead;
  const i64 block = std::min(results::kMaxRunsPerChunk, runs);
  const i64 open_datasets =
      results::kNumDims + sz(results::kRunVariables.size()) + sz(outputs.size());
  i64 writer = add(b.record_bytes, mul(2, heap(b.journal_record_bytes)));
  writer = add(writer, mul(add(block, 1), add(b.record_bytes, kMapNodeBytes)));
  writer = add(writer, heap(mul(block, mul(rows, std::max(params, agents)), 8)));
  writer = add(writer, heap(kScaleWriteValues * 8));
  writer = add(writer, add(mul(open_datasets, 4 * results::kChunkBytes),
                           kHdf5MetadataCacheBytes + kHdf5FreeListBytes + kHdf5FilterBytes));
  writer = add(writer, add(add(heap(mul(runs, 8)), mul(2, heap(mul(runs, 16)))), heap(runs / 8 + 8)));
  b.writer_bytes = writer;
  b.memory_bytes = add(b.engine_bytes, add(b.queue_bytes, b.writer_bytes));

  b.journal_bytes = add(add(kJournalHeaderBytes, sz(study.resolved_toml.size())), mul(runs, b.journal_record_bytes));
  b.result_file_bytes = result_file_bytes(study, episodes, runs);
  b.disk_bytes = add(b.journal_bytes, b.result_file_bytes);
  return b;
}

std::int64_t meminfo_available_bytes(const std::string& meminfo_text) {
  std::istringstream in(meminfo_text);
  std::string line;
  while (std::getline(in, line)) {
    long long kib = 0;
    if (std::sscanf(line.c_str(), "MemAvailable: %lld kB", &kib) == 1 && kib >= 0) return mul(kib, 1024);
  }
  return -1;
}

std::int64_t cgroup_available_bytes(const std::string& mount, const std::string& path, const std::string& limit_file,
                                    const std::string& usage_file, const std::string& inactive_key) {
  i64 best = -1;
  std::string p = path.empty() ? "/" : path;
  while (true) {  // the cgroup, then each ancestor up to the hierarchy's root
    const std::string dir = mount + (p == "/" ? "" : p);
    const i64 limit = read_number(dir + "/" + limit_file);
    if (limit >= 0 && limit < kNoLimit) {
      const i64 usage = std::max<i64>(read_number(dir + "/" + usage_file), 0);
      const i64 inactive = std::max<i64>(stat_value(dir + "/memory.stat", inactive_key), 0);
      const i64 room = std::max<i64>(0, add(limit - std::min(usage, limit), inactive));
      best = best < 0 ? room : std::min(best, room);
    }
    if (p == "/") break;
    const std::size_t slash = p.find_last_of('/');
    p = slash == 0 || slash == std::string::npos ? "/" : p.substr(0, slash);
  }
  return best;
}

std::int64_t available_memory_bytes() {
  i64 best = meminfo_available_bytes(read_text("/proc/meminfo"));
  const auto lower = [&](i64 v) {
    if (v >= 0) best = best < 0 ? v : std::min(best, v);
  };
  // /proc/self/cgroup: "0::/path" (v2) and "N:memory:/path" (v1, hybrid hierarchies).
  std::istringstream in(read_text("/proc/self/cgroup"));
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t a = line.find(':'), b = a == std::string::npos ? a : line.find(':', a + 1);
    if (b == std::string::npos) continue;
    const std::string controllers = line.substr(a + 1, b - a - 1), path = line.substr(b + 1);
    if (line.compare(0, a, "0") == 0 && controllers.empty()) {
      const std::string mount = read_text("/sys/fs/cgroup/cgroup.controllers").empty() &&
                                        !read_text("/sys/fs/cgroup/unified/cgroup.controllers").empty()
                                    ? "/sys/fs/cgroup/unified"
                                    : "/sys/fs/cgroup";
      lower(cgroup_available_bytes(mount, path, "memory.max", "memory.current", "inactive_file"));
    } else if (("," + controllers + ",").find(",memory,") != std::string::npos) {
      lower(cgroup_available_bytes("/sys/fs/cgroup/memory", path, "memory.limit_in_bytes", "memory.usage_in_bytes",
                                   "total_inactive_file"));
    }
  }
  return best;
}

std::int64_t available_disk_bytes(const std::string& directory) {
  struct statvfs s {};
  if (statvfs(directory.empty() ? "." : directory.c_str(), &s) != 0) return -1;
  return mul(static_cast<i64>(s.f_bavail), static_cast<i64>(s.f_frsize));
}

std::string human_bytes(std::int64_t bytes) {
  if (bytes < 0) return "unknown";
  if (bytes == kUnboundedBytes) return "more than 8 EiB";
  if (bytes < 1024) return std::to_string(bytes) + " B";
  static const char* const kUnits[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double v = static_cast<double>(bytes) / 1024;
  int unit = 0;
  while (v >= 1024 && unit < 5) {
    v /= 1024;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, v < 100 ? "%.1f %s" : "%.0f %s", v, kUnits[unit]);
  return text;
}

std::string check_resources(const ResourceBounds& b, std::int64_t memory_available, std::int64_t disk_available,
                            const std::string& output_dir) {
  const bool memory = memory_available >= 0 && b.memory_bytes > memory_available;
  const bool disk = disk_available >= 0 && b.disk_bytes > disk_available;
  if (!memory && !disk) return "";
  std::vector<std::string> needs, hints;
  const auto hint = [&](const std::string& h) {
    if (std::find(hints.begin(), hints.end(), h) == hints.end()) hints.push_back(h);
  };
  // Hints name what the larger share of a record comes from, traces or episode returns.
  const bool traces = b.record_trace_bytes * 10 >= b.record_bytes;
  const bool episodes = b.record_episode_bytes > 0 && b.record_episode_bytes * 10 >= b.record_bytes;
  const auto record_hints = [&] {
    if (traces) hint("learning.max_updates");
    if (traces && b.rbf_policy) hint("agents.*.rbf_grid");
    if (episodes) hint("learning.max_episodes (or record.episodes = false)");
  };
  if (memory) {
    needs.push_back(human_bytes(b.memory_bytes) + " of memory (" + human_bytes(b.engine_lane_bytes) + " per lane × " +
                    std::to_string(b.lanes) + " lanes = " + human_bytes(mul(b.lanes, b.engine_lane_bytes)) +
                    ", record queue " + std::to_string(b.queue_records) + " × " + human_bytes(b.record_bytes) +
                    " = " + human_bytes(b.queue_bytes) + ", writers " + human_bytes(b.writer_bytes) + "), " + human_bytes(memory_available) + " available");
    record_hints();
    if (b.lanes > 1) hint("--lanes");
  }
  if (disk) {
    needs.push_back(human_bytes(b.disk_bytes) + " of disk in " + (output_dir.empty() ? "the output directory" : output_dir) +
                    " (run journal " + human_bytes(b.journal_bytes) + " + result file " +
                    human_bytes(b.result_file_bytes) + "), " + human_bytes(disk_available) + " available");
    hint("study.replicates");
    hint("the sweep's cells");
    record_hints();
  }
  std::string out = "needs at most " + needs[0];
  if (needs.size() > 1) out += " and at most " + needs[1];
  return out + "; reduce " + join_or(hints) + ", or pass --ignore-resource-limits";
}

std::string resource_plan_text(const ResourceBounds& b, std::int64_t memory_available, std::int64_t disk_available,
                               const std::string& output_dir) {
  const auto verdict = [](std::int64_t need, std::int64_t available) -> std::string {
    if (available < 0) return "available unknown, not checked";
    return human_bytes(available) + " available" + (need > available ? " → EXCEEDED" : " → fits");
  };
  std::ostringstream os;
  os << "resources (upper bounds for hmco run with " << b.threads << " threads and " << b.lanes
     << " lanes; --threads/--lanes change them):\n";
  os << "  memory ≤ " << human_bytes(b.memory_bytes) << ": " << b.lanes << " lanes × "
     << human_bytes(b.engine_lane_bytes) << " + " << b.threads << " threads' blocks and stacks "
     << human_bytes(add(mul(b.blocks, b.engine_block_bytes), mul(b.threads, b.thread_bytes))) << " + record queue "
     << b.queue_records << " × " << human_bytes(b.record_bytes) << " = " << human_bytes(b.queue_bytes) << " + writers " << human_bytes(b.writer_bytes)
     << "; " << verdict(b.memory_bytes, memory_available) << "\n";
  os << "  disk ≤ " << human_bytes(b.disk_bytes) << " in " << output_dir << ": run journal (OUT.h5.partial) "
     << human_bytes(b.journal_bytes) << " + result file " << human_bytes(b.result_file_bytes) << "; "
     << verdict(b.disk_bytes, disk_available) << "\n";
  const std::string refusal = check_resources(b, memory_available, disk_available, output_dir);
  if (refusal.empty()) os << "  hmco run: fits\n";
  else os << "  hmco run would refuse this study (exit 2): " << refusal << "\n";
  return os.str();
}

}  // namespace hmco::cli
