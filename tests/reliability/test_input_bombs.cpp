// Inputs that could hang hmco or make it allocate without bound: a FIFO (or a device) in place of
// every input, forged journals whose headers claim what their records and config do not, a sweep
// axis of 100 000 values, SIGTERM while a sweep expands, a shard of a huge study, and a result
// file too large to hold in memory. Timeouts (child_process.hpp) are only the net that turns a
// hang into a failure, never a performance check.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstring>
#include <fstream>

#include "analysis/results/file_checksum.hpp"
#include "tests/reliability/study_fixtures.hpp"
#include "tests/sanitized.hpp"
#include "tests/test_paths.hpp"

namespace hmco::reliability {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

std::vector<std::string> hmco(std::vector<std::string> args) {
  args.insert(args.begin(), hmco::test::hmco_exe());
  return args;
}

void make_fifo(const fs::path& path) { ASSERT_EQ(::mkfifo(path.c_str(), 0644), 0) << path << ": " << std::strerror(errno); }

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A one-axis joystick sweep of `values` values of agents.machine.sigma (fast per cell: horizon 1).
std::string axis_study(std::int64_t values) {
  std::string text = "[scenario]\nkind = \"joystick\"\nhorizon = 1\n[sweep]\n\"agents.machine.sigma\" = [";
  for (std::int64_t i = 0; i < values; ++i) {
    if (i) text += ", ";
    text += std::to_string(0.01 + 1e-9 * static_cast<double>(i));
  }
  return text + "]\n";
}

TEST(InputBombs, EveryInputThatIsAFifoOrADeviceIsRefusedAtOnce) {
  const fs::path dir = scratch_dir();
  make_fifo(dir / "study.toml");
  make_fifo(dir / "fifo.h5");
  make_fifo(dir / "x.h5.partial");
  fs::copy_file(small_study().toml, dir / "small.toml");
  make_fifo(dir / "r.h5.partial");  // the journal --resume would read
  const std::string not_regular = "not a regular file";
  const std::vector<std::pair<std::vector<std::string>, std::string>> commands = {
      {{"plan", "study.toml"}, not_regular},
      {{"run", "study.toml", "-o", "s.h5"}, not_regular},
      {{"simulate", "study.toml"}, not_regular},
      {{"plan", "/dev/zero"}, not_regular},
      {{"summarize", "fifo.h5"}, not_regular},
      {{"summarize", "x.h5.partial"}, not_regular},
      {{"summarize", "/dev/zero"}, not_regular},
      // The output's claim looks at its working files first (output_files.hpp) and names the FIFO.
      {{"run", "small.toml", "-o", "r.h5", "--resume", "-q"}, "r.h5.partial exists and is a FIFO"},
      {{"merge", "-o", "m.h5", "fifo.h5"}, not_regular},
  };
  for (const auto& [args, says] : commands) {
    std::string shown;
    for (const std::string& a : args) shown += a + " ";
    SCOPED_TRACE(shown);
    const Outcome o = run(hmco(args), dir, "fifo");
    ASSERT_TRUE(exited_cleanly(o));
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_THAT(o.err, HasSubstr(says));
  }
  for (const char* made : {"s.h5", "m.h5", "r.h5", "s.h5.partial", "m.h5.building"}) EXPECT_FALSE(fs::exists(dir / made));
}

TEST(InputBombs, AFifoInPlaceOfTheLockDoesNotHangTheSummaryOfAJournal) {
  const fs::path dir = scratch_dir();
  fs::copy_file(complete_journal(), dir / "j.h5.partial");
  make_fifo(dir / "j.h5.lock");
  const Outcome o = run(hmco({"summarize", "j.h5.partial"}), dir, "lock");
  ASSERT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("120 of 120 runs in the journal"));
}

// The journal's header with one of its numbers replaced (the shape's eight int64 — runs replicates
// updates params agents episodes first_run end_run — end its payload but for the u32 count of
// scenario outputs, 0 for these joystick studies) and its CRC made valid again.
void forge_header_number(const fs::path& journal, int which, std::int64_t value) {
  std::fstream f(journal, std::ios::in | std::ios::out | std::ios::binary);
  char head[20];
  f.read(head, 20);
  std::uint32_t length = 0;
  std::memcpy(&length, head + 12, 4);
  std::string payload(length, '\0');
  f.read(payload.data(), length);
  std::uint32_t outputs = 1;
  std::memcpy(&outputs, payload.data() + payload.size() - 4, 4);
  ASSERT_EQ(outputs, 0u) << "a study without scenario outputs";
  std::memcpy(payload.data() + payload.size() - 4 - 64 + 8 * which, &value, 8);
  const std::uint32_t crc = results::crc32_update(0, payload.data(), payload.size());
  f.seekp(16);
  f.write(reinterpret_cast<const char*>(&crc), 4);
  f.write(payload.data(), length);
}

TEST(InputBombs, ForgedJournalHeadersAreRefusedWithoutAllocatingWhatTheyClaim) {
  const fs::path dir = scratch_dir();
  struct Forgery {
    const char* name;
    std::vector<std::pair<int, std::int64_t>> numbers;  // (which, value)
    std::string says;
  };
  // Each under a 2 GiB address space: a dense index of 2^30 runs alone would be 8 GiB, and a
  // snapshot of them terabytes. The records (of 2 cells × 60 replicates, one param and agent) no
  // longer fit a header with other params or agents, so none is read; the config then disagrees.
  const std::vector<Forgery> forgeries = {
      {"runs_2_30", {{0, std::int64_t{1} << 30}, {1, std::int64_t{1} << 23}}, "a summary of its study (1073741824 runs) needs"},
      {"runs_2_40", {{0, std::int64_t{1} << 40}}, "runs = 1099511627776, allowed [1, 1000000000000]"},
      {"params", {{3, 2}}, "params: the header says 2, the config 1"},
      {"agents", {{4, 65}}, "agents: the header says 65, the config 1"},
  };
  for (const Forgery& f : forgeries) {
    SCOPED_TRACE(f.name);
    const fs::path journal = dir / (std::string(f.name) + ".h5.partial");
    fs::copy_file(complete_journal(), journal);
    for (const auto& [which, value] : f.numbers) forge_header_number(journal, which, value);
#ifdef HMCO_SANITIZED
    // A sanitized hmco cannot run under an address-space cap (tests/sanitized.hpp): here the pass
    // checks the answer; the release pass checks it under the cap, where allocating the claim fails.
    const std::string cap;
#else
    const std::string cap = "ulimit -v 2097152; ";
#endif
    const Outcome o = run_shell(cap + "exec " + std::string(hmco::test::hmco_exe()) + " summarize " +
                                    journal.filename().string(),
                                dir, f.name);
    ASSERT_TRUE(exited_cleanly(o));
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_THAT(o.err, AllOf(HasSubstr(f.says), Not(HasSubstr("ResultWriter")), Not(HasSubstr("out of memory"))));
  }
}

TEST(InputBombs, AProgressRecordWithAnInfiniteWallTimeIsCutOffOnResume) {
  const fs::path dir = scratch_dir(), out = dir / "p.h5";
  const fs::path journal = journal_with_runs(out, 30);
  // A progress record (kind 2, 24 bytes: f64 wall_seconds, i64 env_steps, i32 threads, i32 lanes)
  // with wall_seconds = inf, framed and checksummed as a valid record.
  std::string payload(24, '\0');
  const double inf = std::numeric_limits<double>::infinity();
  std::memcpy(payload.data(), &inf, 8);
  std::string frame(24, '\0');
  const std::uint32_t kind = 2, crc = results::crc32_update(0, payload.data(), payload.size());
  const std::uint64_t length = payload.size();
  std::memcpy(frame.data(), "RREC", 4);
  std::memcpy(frame.data() + 4, &kind, 4);
  std::memcpy(frame.data() + 8, &length, 8);
  std::memcpy(frame.data() + 16, &crc, 4);
  std::ofstream(journal, std::ios::binary | std::ios::app) << frame << payload;
  const Outcome o = run(hmco_run(fast(), out, {"--resume"}), dir, "resume");
  ASSERT_TRUE(exited_cleanly(o));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, AllOf(HasSubstr("wall_seconds = inf"), HasSubstr("cut off")));
  EXPECT_TRUE(std::isfinite(results::read_results(out.string()).meta.wall_seconds));
}

TEST(InputBombs, AHundredThousandValueAxisPlansInLinearTime) {
  // Quadratic (a copy of the whole tree, [sweep] included, per cell), 20 000 values took 20 s and
  // this would take longer than the timeout; linear, it is about a second.
  // Under a sanitizer (which is here for memory and thread errors, and slows the expansion 10-20x)
  // 20 000 values; the Release pass checks the 100 000.
#ifdef HMCO_SANITIZED
  constexpr int kValues = 20000;
#else
  constexpr int kValues = 100000;
#endif
  const fs::path dir = scratch_dir();
  write_text(dir / "axis.toml", axis_study(kValues));
  const Outcome o = run(hmco({"plan", "axis.toml"}), dir, "plan");
  ASSERT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("cells: " + std::to_string(kValues)));
}

TEST(InputBombs, SigtermDuringALongSweepExpansionExits130) {
  // 10^6 values take seconds to check and expand; the first SIGTERM ends plan and run there (run
  // writing nothing).
  const fs::path dir = scratch_dir();
  write_text(dir / "million.toml", axis_study(1000000));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"plan", "million.toml"}, {"run", "million.toml", "-o", "million.h5"}}) {
    SCOPED_TRACE(args[0]);
    Child child(hmco(args), dir, args[0]);
    sleep_ms(700);
    ASSERT_TRUE(child.running()) << "expanded 10^6 cells in 0.7 s: nothing left to interrupt";
    child.signal(SIGTERM);
    const Outcome o = child.wait();
    ASSERT_TRUE(exited_cleanly(o));
    EXPECT_EQ(o.code, 130) << o.err;
    EXPECT_THAT(o.err, ::testing::ContainsRegex("interrupted while (checking|expanding) the sweep"));
  }
  EXPECT_THAT(files_in(dir), Not(::testing::Contains(HasSubstr("million.h5"))));
}

TEST(InputBombs, AShardIsBoundedByItsOwnRunsAndASummaryByTheMemoryThereIs) {
  // 10^7 runs; the shard 0/200000 holds 50 of them. The whole study needs terabytes, the shard
  // megabytes: it runs. Its result file has the whole study's run dimension, so a summary of it
  // would hold 10^7 runs × 1001 trace rows in memory: refused with the numbers, exit 2.
  const fs::path dir = scratch_dir();
  write_text(dir / "huge.toml",
             "[study]\nreplicates = 10000000\n[scenario]\nkind = \"joystick\"\nhorizon = 1\n"
             "[learning]\nmax_updates = 1000\nn_min = 2\nn_max = 2\n");
  const Outcome shard = run(hmco({"run", "huge.toml", "--shard", "0/200000", "-o", "shard.h5", "-q", "--threads", "1"}),
                            dir, "shard");
  ASSERT_TRUE(exited_cleanly(shard));
  ASSERT_EQ(shard.code, 0) << shard.err;
  const Outcome summary = run(hmco({"summarize", "shard.h5"}), dir, "summary");
  ASSERT_TRUE(exited_cleanly(summary));
  EXPECT_EQ(summary.code, 2) << summary.err;
  EXPECT_THAT(summary.err, AllOf(HasSubstr("holding its 10000000 runs in memory needs"), HasSubstr("available")));
}

}  // namespace
}  // namespace hmco::reliability
