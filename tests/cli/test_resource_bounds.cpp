// resource_bounds: the exact journal-record formula, how the bounds grow with max_updates, params,
// episodes and replicates, the refusal messages, the /proc and cgroup parsers, and that the memory
// bound really bounds what the engine allocates (measured in-process: the capacities of the
// records it hands over, and glibc's count of heap bytes in use while a block of lanes runs).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numeric>

#include "engine/block_runner.hpp"
#include "engine/runner.hpp"
#include "engine/scenarios/joystick/joystick_builders.hpp"
#include "engine/scenarios/joystick/joystick_human.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/scenarios/seesaw/seesaw_builders.hpp"
#include "engine/study_builders.hpp"
#include "studies/cli/resource_bounds.hpp"
#include "studies/config/study_loader.hpp"
#include "tests/cli/cli_process.hpp"
#include "tests/plugins/reach_linked.hpp"
#include "tests/test_paths.hpp"

namespace hmco::cli {
namespace {

namespace fs = std::filesystem;
using i64 = std::int64_t;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A one-agent joystick study; rbf_grid 0 = the rotation family (P = 1), n = an n×n grid (P = n²).
Study joystick_study(int rbf_grid, int max_updates, int replicates, bool episodes = false,
                     i64 max_episodes = 1000000) {
  CellOptions c;
  c.scenario = ScenarioKind::kJoystick;
  joystick_options(c).twist_rad = 10 * kDeg;
  joystick_options(c).twist_end_rad = 10 * kDeg;
  c.agents.push_back(joystick_agent("machine", 0.0, 0.1, rbf_grid));
  c.learning.max_updates = max_updates;
  c.learning.max_episodes = max_episodes;
  c.record_episodes = episodes;
  return single_cell_study(c, replicates, 1, "bounds");
}

// The bytes one run puts in the journal, written out from the record layout (run_journal.hpp):
// 32 framing + 64 fixed + 7 counts of 8 B, then theta, grad (rows·P f64), return_mean (rows f64),
// loop_episodes (rows i32), sigma (rows·A f64), theta_final (P f64), episodes (f64); then each
// scenario output: a count and rows f64 (per update) or one f64 (per run).
i64 journal_formula(i64 rows, i64 p, i64 a, i64 e, i64 per_update_outputs = 0, i64 per_run_outputs = 0) {
  return 32 + 64 + 7 * 8 + rows * (8 * p + 8 * p + 8 + 4 + 8 * a) + 8 * p + 8 * e +
         per_update_outputs * (8 + 8 * rows) + per_run_outputs * (8 + 8);
}

// The trace bytes of a padded joystick run (no scenario outputs; result file per row: theta, grad,
// return_mean, n_loop_episodes, sigma), the same row as the journal's.
i64 row_bytes(i64 p, i64 a) { return 16 * p + 12 + 8 * a; }

// Bytes the engine reserved in a record it handed over: its vectors' capacities.
i64 reserved_bytes(const RunRecord& r) {
  return static_cast<i64>(sizeof(RunRecord)) +
         static_cast<i64>(8 * (r.theta.capacity() + r.grad.capacity() + r.return_mean.capacity() +
                               r.sigma.capacity() + r.theta_final.capacity() + r.episode_returns.capacity()) +
                          4 * r.loop_episodes.capacity()) +
         static_cast<i64>(sizeof(std::vector<double>) * r.outputs.capacity()) + [&] {
           i64 outputs = 0;  // the scenario outputs' rows
           for (const std::vector<double>& o : r.outputs) outputs += 8 * static_cast<i64>(o.capacity());
           return outputs;
         }();
}

TEST(ResourceBounds, JournalRecordIsTheRecordLayout) {
  EXPECT_EQ(journal_record_bytes(1, 1, 1, 0), journal_formula(1, 1, 1, 0));
  EXPECT_EQ(journal_record_bytes(1, 1, 1, 0), 152 + 36 + 8);
  EXPECT_EQ(journal_record_bytes(100001, 1024, 1, 0), journal_formula(100001, 1024, 1, 0));
  EXPECT_EQ(journal_record_bytes(301, 3, 2, 12345), journal_formula(301, 3, 2, 12345));

  for (bool episodes : {false, true}) {
    const Study s = joystick_study(3, 40, 7, episodes, 500);
    const ResourceBounds b = resource_bounds(s, 1, 1);
    const i64 e = episodes ? s.max_episode_rows() : 0;
    EXPECT_EQ(b.journal_record_bytes, journal_formula(s.max_trace_rows(), 9, 1, e));
    // Header allowance (64 KiB) + the config text + one record per run.
    EXPECT_EQ(b.journal_bytes, 65536 + static_cast<i64>(s.resolved_toml.size()) + 7 * b.journal_record_bytes);
    EXPECT_EQ(b.disk_bytes, b.journal_bytes + b.result_file_bytes);
  }
}

TEST(ResourceBounds, ResolvesThreadsAndLanesLikeTheEngine) {
  const Study s = joystick_study(0, 10, 10);
  ResourceBounds b = resource_bounds(s, 3, 0);  // 256 per thread, but never more lanes than runs
  EXPECT_EQ(b.threads, 3);
  EXPECT_EQ(b.lanes, 10);
  EXPECT_EQ(b.blocks, 3);
  b = resource_bounds(s, 2, 4);
  EXPECT_EQ(b.lanes, 4);
  EXPECT_EQ(b.blocks, 2);
  b = resource_bounds(s, 8, 3);
  EXPECT_EQ(b.blocks, 3);                       // one block per thread, at most one per lane
  b = resource_bounds(s, 0, 0);
  EXPECT_EQ(b.threads, tbb::this_task_arena::max_concurrency());
  EXPECT_EQ(b.lanes, std::min<i64>(10, 256LL * b.threads));

  // A dense rbf policy at H = 1024 defaults to 16 lanes per thread (engine/runner.hpp).
  b = resource_bounds(joystick_study(32, 10, 1000), 2, 0);
  EXPECT_EQ(b.lanes, 32);
  EXPECT_EQ(b.lanes, 2 * default_lanes_per_thread(joystick_study(32, 10, 1000)));

  const Study big = joystick_study(0, 10, 100000);
  b = resource_bounds(big, 2, 0);
  EXPECT_EQ(b.lanes, 512);
  EXPECT_EQ(b.engine_bytes, 512 * b.engine_lane_bytes + 2 * b.engine_block_bytes + 2 * b.thread_bytes);
  EXPECT_EQ(b.queue_records, kRecordQueueCapacity);
  EXPECT_EQ(b.memory_bytes, b.engine_bytes + b.queue_bytes + b.writer_bytes);
  EXPECT_EQ(resource_bounds(s, 2, 0).queue_records, 10);  // never more records than runs
}

TEST(ResourceBounds, GrowWithMaxUpdates) {
  const ResourceBounds a = resource_bounds(joystick_study(4, 100, 50), 1, 4);
  const ResourceBounds b = resource_bounds(joystick_study(4, 1100, 50), 1, 4);
  const i64 rows = 1000, p = 16;
  EXPECT_EQ(b.journal_record_bytes - a.journal_record_bytes, rows * row_bytes(p, 1));
  EXPECT_EQ(b.journal_bytes - a.journal_bytes, 50 * rows * row_bytes(p, 1));
  // Every lane reserves the full trace: at least the values, at most 1/32 + malloc headers more.
  const i64 trace = rows * row_bytes(p, 1);
  EXPECT_GE(b.record_trace_bytes - a.record_trace_bytes, trace);
  EXPECT_LE(b.record_trace_bytes - a.record_trace_bytes, trace + trace / 16);
  EXPECT_GE(b.engine_lane_bytes - a.engine_lane_bytes, trace);
  EXPECT_GE(b.result_file_bytes - a.result_file_bytes, 50 * trace);  // padded to the update dimension
  EXPECT_GT(b.memory_bytes, a.memory_bytes);
}

TEST(ResourceBounds, GrowWithParams) {
  const ResourceBounds a = resource_bounds(joystick_study(2, 200, 10), 1, 2);   // P = 4
  const ResourceBounds b = resource_bounds(joystick_study(5, 200, 10), 1, 2);   // P = 25
  EXPECT_EQ(b.journal_record_bytes - a.journal_record_bytes, 201 * 16 * 21 + 8 * 21);
  EXPECT_GE(b.record_trace_bytes - a.record_trace_bytes, 201 * 16 * 21);
  // Per lane beyond the record: the agent's 7 arrays of H (θ, score, five loop sums) and the
  // joystick's RBF features.
  EXPECT_GE(b.engine_lane_bytes - a.engine_lane_bytes, 201 * 16 * 21 + 8 * 8 * 21);
  EXPECT_GE(b.result_file_bytes - a.result_file_bytes, 10 * (201 * 16 * 21 + 8 * 21));
}

TEST(ResourceBounds, GrowWithRecordedEpisodes) {
  const Study off = joystick_study(0, 100, 20, false, 3000);
  const Study on = joystick_study(0, 100, 20, true, 3000);
  const i64 e = on.max_episode_rows();
  ASSERT_EQ(e, 3000);  // min(max_episodes, max_updates · n_max = 10000)
  const ResourceBounds a = resource_bounds(off, 1, 3), b = resource_bounds(on, 1, 3);
  EXPECT_EQ(a.record_episode_bytes, 0);
  EXPECT_EQ(b.journal_record_bytes - a.journal_record_bytes, 8 * e);
  // episode_returns grows by push_back: capacity bit_ceil(3000) = 4096 values.
  EXPECT_GE(b.record_episode_bytes, 8 * 4096);
  EXPECT_LE(b.record_episode_bytes, 8 * 4096 + 8 * 4096 / 16);
  EXPECT_GE(b.engine_lane_bytes - a.engine_lane_bytes, 8 * 4096);
  EXPECT_GE(b.result_file_bytes - a.result_file_bytes, 20 * 8 * e);
}

TEST(ResourceBounds, GrowWithReplicates) {
  const ResourceBounds a = resource_bounds(joystick_study(1, 100, 1000), 2, 64);
  const ResourceBounds b = resource_bounds(joystick_study(1, 100, 2000), 2, 64);
  EXPECT_EQ(b.journal_bytes - a.journal_bytes, 1000 * a.journal_record_bytes);
  EXPECT_GE(b.result_file_bytes - a.result_file_bytes, 1000 * 101 * row_bytes(1, 1));
  EXPECT_EQ(a.engine_bytes, b.engine_bytes);  // the lanes do not depend on the runs beyond them
  EXPECT_GE(b.writer_bytes, a.writer_bytes);  // per-run lists
}

TEST(ResourceBounds, AShardIsBoundedByItsOwnRuns) {
  // --shard 0/200000 of 10^7 runs is 50 runs: its lanes, queue, journal, per-run lists and result
  // chunks follow those 50; only the file's whole-study parts (the run dimension scale: 8 B a run)
  // follow the 10^7. (Counting the whole study refused the shard as needing tens of GiB.)
  const Study s = joystick_study(0, 100, 10000000);
  const ResourceBounds all = resource_bounds(s, 1, 0), shard = resource_bounds(s, 1, 0, 50);
  EXPECT_EQ(shard.lanes, 50);
  EXPECT_EQ(shard.queue_records, 50);
  EXPECT_EQ(all.journal_bytes - shard.journal_bytes, (10000000 - 50) * all.journal_record_bytes);
  EXPECT_GT(all.disk_bytes, i64{10} << 30);
  EXPECT_LT(shard.disk_bytes, i64{200} << 20);
  EXPECT_GE(shard.result_file_bytes, 10000000 * 8);  // the run scale of the whole study
  EXPECT_LT(shard.memory_bytes, all.memory_bytes);
  EXPECT_LT(shard.writer_bytes, i64{200} << 20);
  // A shard of every run is the whole study.
  EXPECT_EQ(resource_bounds(s, 1, 0, s.num_runs()).disk_bytes, all.disk_bytes);
}

TEST(ResourceBounds, ResultFileIsItsPaddedDataPlusAllowances) {
  const Study s = joystick_study(4, 1000, 1000);  // R = 1000, U = 1001, P = 16
  const ResourceBounds b = resource_bounds(s, 1, 1);
  // Uncompressed per run: the padded traces, theta_final and the scalar variables.
  const i64 raw = 1000 * (1001 * row_bytes(16, 1) + 8 * 16 + 4 + 4 + 1 + 4 + 8 + 8 + 4);
  EXPECT_GE(b.result_file_bytes, raw);
  EXPECT_LE(b.result_file_bytes, raw + raw / 50 + (i64{2} << 20));  // deflate bound, chunk index, headers
}

TEST(ResourceBounds, TheIssueConfigsAreRefused) {
  // rbf_grid = 32, max_updates = 100000: 1.6 GB of trace reserved per lane.
  const Study rbf = joystick_study(32, 100000, 512);
  const ResourceBounds b = resource_bounds(rbf, 2, 0);
  EXPECT_EQ(b.lanes, 32);  // dense H = 1024: 16 lanes per thread (engine/runner.hpp default_lanes_per_thread)
  EXPECT_GE(b.engine_lane_bytes, 2 * i64{100001} * 1024 * 8);
  EXPECT_LE(b.engine_lane_bytes, 2 * i64{100001} * 1024 * 8 * 105 / 100);
  const std::string m = check_resources(b, i64{22} << 30, i64{1} << 50, "/data");
  EXPECT_NE(m.find("per lane × 32 lanes"), std::string::npos) << m;
  EXPECT_NE(m.find("of memory"), std::string::npos) << m;
  EXPECT_NE(m.find("22.0 GiB available"), std::string::npos) << m;
  EXPECT_NE(m.find("learning.max_updates"), std::string::npos) << m;
  EXPECT_NE(m.find("--lanes"), std::string::npos) << m;
  EXPECT_NE(m.find("--ignore-resource-limits"), std::string::npos) << m;
  EXPECT_EQ(m.find("of disk"), std::string::npos) << m;

  // record.episodes with a huge max_episodes (and n_max large enough not to cap it).
  Study episodes = joystick_study(0, 100000, 100, true, 1000000000000LL);
  episodes.cells[0].learning.n_max = 10000000;
  const ResourceBounds e = resource_bounds(episodes, 1, 1);
  EXPECT_GE(e.journal_record_bytes, 8 * i64{1000000000000});
  const std::string d = check_resources(e, -1, i64{500} << 30, "/data");
  EXPECT_NE(d.find("of disk in /data"), std::string::npos) << d;
  EXPECT_NE(d.find("record.episodes"), std::string::npos) << d;

  // A 10^7-replicate grid (the preset's 2 cells): tens of GiB of journal and result file.
  const Study replicates = config::load_study_file(testing::preset("thesis/joystick_beta10.toml"),
                                                   {"study.replicates=10000000"});
  const ResourceBounds r = resource_bounds(replicates, 2, 0);
  EXPECT_GE(r.journal_bytes, 20000000 * journal_formula(101, 1, 1, 0));
  EXPECT_GE(r.result_file_bytes, 20000000 * 101 * row_bytes(1, 1));
  const std::string rd = check_resources(r, -1, i64{50} << 30, "/data");
  EXPECT_NE(rd.find("of disk in /data"), std::string::npos) << rd;
  EXPECT_NE(rd.find("study.replicates"), std::string::npos) << rd;

  // Beyond int64: 4 cells × 2·10^9 replicates of the rbf run saturate instead of overflowing.
  Study grid = joystick_study(32, 100000, 2000000000);
  for (int i = 1; i < 4; ++i) grid.cells.push_back(grid.cells[0]);
  grid.cell_index.assign(4, {});
  const ResourceBounds g = resource_bounds(grid, 4, 0);
  EXPECT_EQ(g.disk_bytes, kUnboundedBytes);
  EXPECT_EQ(human_bytes(g.disk_bytes), "more than 8 EiB");
  EXPECT_NE(check_resources(g, i64{1} << 40, i64{1} << 50, "/data").find("more than 8 EiB of disk"), std::string::npos);
}

TEST(ResourceBounds, CheckResourcesMessages) {
  ResourceBounds b;
  b.lanes = 4;
  b.engine_lane_bytes = i64{3} << 30;
  b.record_bytes = b.record_trace_bytes = i64{3} << 30;
  b.queue_records = 4;
  b.queue_bytes = i64{12} << 30;
  b.writer_bytes = i64{100} << 20;
  b.memory_bytes = i64{30} << 30;
  b.journal_bytes = i64{10} << 30;
  b.result_file_bytes = i64{12} << 30;
  b.disk_bytes = i64{22} << 30;
  EXPECT_EQ(check_resources(b, i64{31} << 30, i64{23} << 30, "/out"), "");
  EXPECT_EQ(check_resources(b, -1, -1, "/out"), "");  // unknown: not checked
  EXPECT_EQ(check_resources(b, b.memory_bytes, b.disk_bytes, "/out"), "");  // equal fits

  const std::string m = check_resources(b, i64{8} << 30, -1, "/out");
  EXPECT_EQ(m, "needs at most 30.0 GiB of memory (3.0 GiB per lane × 4 lanes = 12.0 GiB, record queue 4 × 3.0 GiB = "
               "12.0 GiB, writers 100 MiB), 8.0 GiB available; reduce learning.max_updates or --lanes, or pass "
               "--ignore-resource-limits");
  b.rbf_policy = true;
  const std::string d = check_resources(b, -1, i64{1} << 30, "/out");
  EXPECT_EQ(d, "needs at most 22.0 GiB of disk in /out (run journal 10.0 GiB + result file 12.0 GiB), 1.0 GiB "
               "available; reduce study.replicates, the sweep's cells, learning.max_updates or agents.*.rbf_grid, or "
               "pass --ignore-resource-limits");
  const std::string both = check_resources(b, 0, 0, "");
  EXPECT_NE(both.find("of memory"), std::string::npos) << both;
  EXPECT_NE(both.find(" and at most 22.0 GiB of disk in the output directory"), std::string::npos) << both;
}

TEST(ResourceBounds, HumanBytes) {
  EXPECT_EQ(human_bytes(0), "0 B");
  EXPECT_EQ(human_bytes(512), "512 B");
  EXPECT_EQ(human_bytes(1536), "1.5 KiB");
  EXPECT_EQ(human_bytes(i64{1717986918}), "1.6 GiB");
  EXPECT_EQ(human_bytes(i64{819} << 30), "819 GiB");
  EXPECT_EQ(human_bytes(-1), "unknown");
  EXPECT_EQ(human_bytes(kUnboundedBytes), "more than 8 EiB");
}

TEST(ResourceBounds, PlanTextSaysWhatWouldBeRefused) {
  const ResourceBounds b = resource_bounds(joystick_study(0, 100, 10), 1, 0);
  const std::string fits = resource_plan_text(b, i64{1} << 40, i64{1} << 40, "/out");
  EXPECT_NE(fits.find("memory ≤ "), std::string::npos) << fits;
  EXPECT_NE(fits.find("disk ≤ "), std::string::npos) << fits;
  EXPECT_NE(fits.find("hmco run: fits"), std::string::npos) << fits;
  const std::string refused = resource_plan_text(b, 1, -1, "/out");
  EXPECT_NE(refused.find("EXCEEDED"), std::string::npos) << refused;
  EXPECT_NE(refused.find("available unknown, not checked"), std::string::npos) << refused;
  EXPECT_NE(refused.find("hmco run would refuse this study (exit 2): needs at most"), std::string::npos) << refused;
}

// ---- available memory and disk ----

TEST(ResourceBounds, ParsesMeminfo) {
  EXPECT_EQ(meminfo_available_bytes("MemTotal:       24683548 kB\nMemFree: 1 kB\nMemAvailable:   23882940 kB\n"),
            i64{23882940} * 1024);
  EXPECT_EQ(meminfo_available_bytes("MemTotal: 5 kB\n"), -1);
  EXPECT_EQ(meminfo_available_bytes(""), -1);
}

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST(ResourceBounds, CgroupLimitsOfTheGroupAndItsAncestors) {
  const fs::path root = testing::scratch_dir("resource_bounds_cgroup");
  // v2: the group has room 1000 − 400 + 100 (inactive file cache); its parent has no limit.
  write_file(root / "a/b/memory.max", "1000\n");
  write_file(root / "a/b/memory.current", "400\n");
  write_file(root / "a/b/memory.stat", "anon 300\nfile 100\ninactive_file 100\n");
  write_file(root / "a/memory.max", "max\n");
  write_file(root / "a/memory.current", "5000\n");
  EXPECT_EQ(cgroup_available_bytes(root.string(), "/a/b", "memory.max", "memory.current", "inactive_file"), 700);
  // A tighter ancestor wins.
  write_file(root / "a/memory.max", "5100\n");
  EXPECT_EQ(cgroup_available_bytes(root.string(), "/a/b", "memory.max", "memory.current", "inactive_file"), 100);
  // Over the limit: no room (not negative).
  write_file(root / "a/b/memory.current", "2000\n");
  write_file(root / "a/b/memory.stat", "inactive_file 0\n");
  EXPECT_EQ(cgroup_available_bytes(root.string(), "/a/b", "memory.max", "memory.current", "inactive_file"), 0);
  // No limit anywhere; a path that does not exist under the mount.
  EXPECT_EQ(cgroup_available_bytes(root.string(), "/x/y", "memory.max", "memory.current", "inactive_file"), -1);
  // v1: "no limit" is reported as a huge number.
  write_file(root / "v1/g/memory.limit_in_bytes", "9223372036854771712\n");
  write_file(root / "v1/g/memory.usage_in_bytes", "123\n");
  EXPECT_EQ(cgroup_available_bytes((root / "v1").string(), "/g", "memory.limit_in_bytes", "memory.usage_in_bytes",
                                   "total_inactive_file"),
            -1);
  write_file(root / "v1/g/memory.limit_in_bytes", "1000\n");
  write_file(root / "v1/g/memory.stat", "cache 50\ntotal_inactive_file 50\n");
  EXPECT_EQ(cgroup_available_bytes((root / "v1").string(), "/g", "memory.limit_in_bytes", "memory.usage_in_bytes",
                                   "total_inactive_file"),
            1000 - 123 + 50);
}

TEST(ResourceBounds, AvailableOnThisMachine) {
  const i64 memory = available_memory_bytes();
  EXPECT_GT(memory, 0);  // Linux always has /proc/meminfo
  EXPECT_LE(memory, meminfo_available_bytes([] {
              std::ifstream in("/proc/meminfo");
              return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
            }()) + (i64{1} << 30));  // never more than MemAvailable (which moves a little meanwhile)
  EXPECT_GT(available_disk_bytes(hmco::test::binary_dir()), 0);
  EXPECT_EQ(available_disk_bytes("/no/such/directory/for/hmco"), -1);
}

// ---- the memory bound against the engine ----

// Heap bytes in use by this process (main arena + mmapped blocks); −1 where glibc's allocator is
// absent or replaced (AddressSanitizer and ThreadSanitizer bring their own, which mallinfo2 does not see).
#if defined(__has_feature)  // clang says so by __has_feature, gcc by __SANITIZE_*__
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define HMCO_OWN_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HMCO_OWN_ALLOCATOR 1
#endif
i64 heap_in_use() {
#if defined(HMCO_OWN_ALLOCATOR)
  return -1;
#elif defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 m = mallinfo2();
  return static_cast<i64>(m.uordblks + m.hblkhd);
#else
  return -1;
#endif
}

// Runs `study` in one block of `lanes` lanes on this thread and checks, at every finished run,
// the heap in use since before the block existed against lanes·lane + block bytes, and every
// record against the record and journal bounds. Deterministic: one thread, a fixed seed, no
// timing; the only other heap users are this function's few fixed allocations.
void expect_engine_within_bounds(const Study& study, int lanes) {
  const ResourceBounds b = resource_bounds(study, 1, lanes);
  ASSERT_EQ(b.lanes, lanes);
  ASSERT_EQ(b.blocks, 1);
  std::vector<std::int64_t> runs(static_cast<std::size_t>(study.num_runs()));
  std::iota(runs.begin(), runs.end(), 0);
  RunQueue queue(&runs);
  const i64 p = study.num_params(), a = study.num_agents();
  const i64 bound = b.lanes * b.engine_lane_bytes + b.blocks * b.engine_block_bytes;
  i64 finished = 0, peak = 0, records_reserved = 0;
  const std::function<void(RunRecord&&)> sink = [&](RunRecord&& rec) {
    if (heap_in_use() >= 0) peak = std::max(peak, heap_in_use());
    ++finished;
    records_reserved = std::max(records_reserved, reserved_bytes(rec));
    EXPECT_LE(reserved_bytes(rec), b.record_bytes) << "run " << rec.spec.run;
    EXPECT_LE(static_cast<i64>(rec.theta.capacity()), study.max_trace_rows() * p);
    i64 journal = journal_formula(rec.rows, p, a, static_cast<i64>(rec.episode_returns.size()));
    for (const std::vector<double>& o : rec.outputs) journal += 8 + 8 * static_cast<i64>(o.size());
    EXPECT_LE(journal, b.journal_record_bytes) << "run " << rec.spec.run;
  };
  const i64 baseline = heap_in_use();
  {
    BlockRunner block(study, lanes);
    if (baseline >= 0) peak = std::max(peak, heap_in_use());
    block.run(&queue, sink, nullptr);
  }
  EXPECT_EQ(finished, study.num_runs());
  // The engine reserves the whole trace for every lane: the records it hands over show it.
  EXPECT_GE(records_reserved, static_cast<i64>(sizeof(RunRecord)) + 2 * 8 * study.max_trace_rows() * p);
  if (baseline < 0) GTEST_SKIP() << "no mallinfo2: heap use not measured";
  const i64 used = peak - baseline;
  EXPECT_GE(used, lanes * 2 * 8 * study.max_trace_rows() * p) << "the measurement sees the reservations";
  EXPECT_LE(used, bound) << "heap in use " << used << " B, bound " << bound << " B";
}

TEST(ResourceBounds, JoystickRbfEngineStaysWithinTheBound) {
  Study s = joystick_study(4, 2000, 12, true, 5000);  // P = 16: 256 KiB per trace, above the mmap threshold
  s.cells[0].learning.theta_tol = 1e9;                // converged after `patience` updates: a short test
  joystick_options(s.cells[0]).start = StartMode::kRandom;
  expect_engine_within_bounds(s, 5);
  s.cells[0].record_episodes = false;                 // traces and lane state only: the bound is tight
  expect_engine_within_bounds(s, 5);
  Study small = joystick_study(2, 60, 9, true, 5000);  // P = 4: small arrays, in the arena
  small.cells[0].learning.theta_tol = 1e9;
  expect_engine_within_bounds(small, 4);
}

// A human who adapts (engine/MODEL.md §6.4) adds its trace to the record, the journal record and the
// result file; the joystick's human state and the rbf score buffer are in the lane bound.
TEST(ResourceBounds, AdaptingHumanIsCountedAndStaysWithinTheBound) {
  Study fixed = joystick_study(4, 300, 12);
  fixed.cells[0].learning.theta_tol = 1e9;
  joystick_options(fixed.cells[0]).start = StartMode::kRandom;
  CellOptions cell = fixed.cells[0];
  JoystickHumanOptions h;
  h.adapt = JoystickAdapt::kTwoState;
  cell.registered.set(h);
  const Study adapting = single_cell_study(cell, 12, 1, "bounds");
  const ResourceBounds a = resource_bounds(fixed, 1, 4), b = resource_bounds(adapting, 1, 4);
  const i64 rows = adapting.max_trace_rows();
  // Its declared outputs human_x (per update) and human_x_final (per run), counted from the study's list.
  ASSERT_EQ(study_output_columns(adapting).size(), 2u);
  EXPECT_EQ(journal_record_bytes(rows, 16, 1, 0, study_output_columns(adapting)), journal_formula(rows, 16, 1, 0, 1, 1));
  EXPECT_EQ(b.journal_record_bytes, journal_formula(rows, 16, 1, 0, 1, 1));
  EXPECT_EQ(b.journal_record_bytes - a.journal_record_bytes, 8 + 8 * rows + 8 + 8);
  EXPECT_GE(b.record_trace_bytes - a.record_trace_bytes, 8 * rows + 8);
  EXPECT_GE(b.result_file_bytes - a.result_file_bytes, 12 * 8 * (rows + 1));  // human_x (run × update), human_x_final
  expect_engine_within_bounds(adapting, 4);
}

TEST(ResourceBounds, SeesawNaturalTwoAgentsEngineStaysWithinTheBound) {
  CellOptions c;
  c.scenario = ScenarioKind::kSeesaw;
  c.learning.horizon = 120;
  c.learning.gamma = 0.95;
  c.learning.update = UpdateRule::kNatural;  // Fisher sums (lanes × H²) and the LDLT scratch
  c.learning.max_updates = 500;              // no sync: 1 + 2·500 trace rows
  c.learning.theta_tol = 1e9;
  c.agents.push_back(seesaw_agent("m1", {0, 1}, 1.0, 0.0, 1.0));
  c.agents.push_back(seesaw_agent("m2", {1}, 1.0, 0.0, 1.0));
  c.record_episodes = true;
  const Study s = single_cell_study(c, 10, 3, "seesaw");
  ASSERT_EQ(s.max_trace_rows(), 1001);
  expect_engine_within_bounds(s, 3);
}

// Scenarios registered outside the engine (the bandit, the reach example) declare what they
// allocate (ScenarioRegistration::memory): the bound sums it, and the engine stays within.
TEST(ResourceBounds, RegisteredScenariosDeclareTheirMemoryAndStayWithinTheBound) {
  const Study bandit = config::load_study_file(
      std::string(hmco::test::source_dir()) + "/tests/plugins/data/bandit.toml", {"study.replicates=12"});
  expect_engine_within_bounds(bandit, 4);
  // 64 lanes: a per-lane array left out of the reach's declaration would show (measured: without
  // its two histories, 976 B per lane, the bound falls below the heap in use).
  const Study reach = testing::reach_study({"study.replicates=30", "learning.max_updates=2", "learning.n_min=2",
                                            "learning.n_max=3"});
  expect_engine_within_bounds(reach, 64);
}

// Many threads and lanes: every record the engine hands over fits the record bound.
TEST(ResourceBounds, RecordsFromRunStudyFitTheRecordBound) {
  Study s = joystick_study(3, 300, 40, true, 2000);
  s.cells[0].learning.theta_tol = 1e9;
  const ResourceBounds b = resource_bounds(s, 2, 7);
  std::mutex mutex;
  i64 count = 0, largest = 0;
  std::vector<std::int64_t> runs(40);
  std::iota(runs.begin(), runs.end(), 0);
  EngineSummary summary;
  run_study(s, runs, EngineOptions{2, 7}, [&](RunRecord&& rec) {
    std::lock_guard<std::mutex> lock(mutex);
    ++count;
    largest = std::max(largest, reserved_bytes(rec));
  }, nullptr, &summary);
  EXPECT_EQ(count, 40);
  EXPECT_EQ(summary.lanes_used, b.lanes);
  EXPECT_EQ(summary.threads_used, b.threads);
  EXPECT_LE(largest, b.record_bytes);
}

// `hmco plan` prints the bounds (skipped when the program is not built yet).
TEST(ResourceBounds, PlanPrintsTheBounds) {
  if (!fs::exists(hmco::test::hmco_exe())) GTEST_SKIP() << hmco::test::hmco_exe() << " not built";
  const auto r = testing::run_hmco("plan " + testing::preset("thesis/joystick_beta10.toml"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("runs: 200"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("memory ≤ "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("disk ≤ "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run journal (OUT.h5.partial)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hmco run: fits"), std::string::npos) << r.output;
  const auto big = testing::run_hmco("plan " + testing::preset("thesis/joystick_beta10.toml") +
                                     " --set study.replicates=10000000 --set learning.max_updates=100000");
  EXPECT_EQ(big.exit_code, 0) << big.output;  // plan only reports
  EXPECT_NE(big.output.find("hmco run would refuse this study (exit 2)"), std::string::npos) << big.output;
}

}  // namespace
}  // namespace hmco::cli
