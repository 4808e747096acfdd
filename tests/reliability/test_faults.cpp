// Disk full and I/O errors while `hmco run` (and `hmco merge`) write: injected at every write
// point (HMCO_TEST_FAULT, analysis/results/fault_injection.hpp) and, as root, real ones on a small
// tmpfs. Every failure is a clean exit 1 whose message names the journal and prints the resume
// command; the journal keeps every run appended before the failure; the resume, without the
// fault, gives the uninterrupted file and leaves nothing else behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

#include "tests/reliability/study_fixtures.hpp"
#include "tests/test_paths.hpp"

namespace hmco::reliability {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

constexpr std::int64_t kRuns = 120;  // small_study.toml

// The n-th occurrence of `point` fails; `kept` runs are in the journal afterwards (−1: there is no
// journal yet; a journal without runs may be kept or removed).
// hmco_run checkpoints every 10 runs only, so journal_sync occurrences are: 1 = the new journal's
// header, k = after run 10·(k−1), 14 = closing the complete journal before the result file is built.
// h5_write occurs 26 times for this study (13 variables × 2 blocks of runs; the joystick study
// declares no scenario outputs).
struct Fault {
  const char* point;
  int n;
  std::int64_t kept;
};

const Fault kFaults[] = {
    {"journal_create", 1, -1}, {"journal_sync", 1, 0},    {"journal_append", 1, 0}, {"journal_append", 60, 59},
    {"journal_append", 120, 119}, {"journal_sync", 2, 10}, {"journal_sync", 7, 60},  {"journal_sync", 14, kRuns},
    {"h5_create", 1, kRuns},   {"h5_write", 1, kRuns},   {"h5_write", 13, kRuns},   {"h5_write", 26, kRuns},
    {"h5_flush", 1, kRuns},    {"h5_close", 1, kRuns},   {"stamp", 1, kRuns},       {"publish", 1, kRuns},
    {"journal_remove", 1, kRuns},
};

std::string fault_name(const Fault& f) { return std::string(f.point) + "_" + std::to_string(f.n); }
void PrintTo(const Fault& f, std::ostream* os) { *os << f.point << ":" << f.n; }

class InjectedFault : public ::testing::TestWithParam<Fault> {};

TEST_P(InjectedFault, ExitsOneKeepsTheJournalAndResumesToTheSameFile) {
  const Fault& f = GetParam();
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  const std::string setting = "HMCO_TEST_FAULT=" + std::string(f.point) + ":" + std::to_string(f.n);
  const Outcome o = run(hmco_run(fast(), out), dir, "faulted", {setting});
  ASSERT_TRUE(exited_cleanly(o));
  ASSERT_THAT(o.err, HasSubstr("(injected")) << "the fault never fired (exit " << o.code << ")";
  if (std::string(f.point) == "journal_remove") {
    // After the result file is published: a warning; the file is complete, the stale journal intact.
    EXPECT_EQ(o.code, 0) << o.err;
    EXPECT_THAT(o.err, HasSubstr("warning"));
    EXPECT_THAT(o.err, HasSubstr("delete " + journal.string()));
    expect_identical(out, dir);
    EXPECT_EQ(journal_runs(journal), kRuns);
    fs::remove(journal);  // as the warning says
    EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
    return;
  }
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("No space left on device"));
  EXPECT_THAT(o.err, HasSubstr(journal.string())) << "the message must name the journal";
  EXPECT_FALSE(fs::exists(out));
  if (f.kept < 0) {
    EXPECT_FALSE(fs::exists(journal));
  }
  if (!fs::exists(journal)) {
    // No journal (it could not be created, or one without runs was removed again): nothing was
    // done, nothing is left, and the same command starts the study.
    EXPECT_LE(f.kept, 0) << "runs were lost with the journal";
    EXPECT_THAT(files_in(out.parent_path()), IsEmpty());
    const Outcome again = run(hmco_run(fast(), out), dir, "again");
    ASSERT_EQ(again.code, 0) << again.err;
  } else {
    EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5.partial")) << "no .building, no .lock";
    EXPECT_EQ(journal_runs(journal), f.kept);
    EXPECT_THAT(o.err, HasSubstr(f.kept == kRuns ? "all 120 runs are safe in " + journal.string()
                                                 : "the " + std::to_string(f.kept) +
                                                       " finished runs before the failure are safe in " + journal.string()));
    const std::string cmd = printed_resume_command(o.err);
    ASSERT_THAT(cmd, HasSubstr("--resume")) << "no resume command in:\n" << o.err;
    const Outcome resumed = run_shell(cmd, dir, "resumed");
    ASSERT_TRUE(exited_cleanly(resumed));
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_THAT(resumed.err, HasSubstr(std::to_string(f.kept) + " of 120 runs already done"));
  }
  expect_identical(out, dir);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
}

INSTANTIATE_TEST_SUITE_P(EveryWritePoint, InjectedFault, ::testing::ValuesIn(kFaults),
                         [](const auto& info) { return fault_name(info.param); });

// ---- real full file systems (root: a tmpfs) ----

std::int64_t runs_said_safe(const std::string& err) {
  std::smatch m;
  if (std::regex_search(err, m, std::regex("the (\\d+) finished runs before the failure are safe"))) return std::stoll(m[1]);
  if (std::regex_search(err, m, std::regex("all (\\d+) runs are safe"))) return std::stoll(m[1]);
  return -1;
}

#define REQUIRE_TMPFS(fs)       \
  if (!(fs).mounted())          \
  GTEST_SKIP() << "needs root and mount(2) to make a small tmpfs"

// A tmpfs size (mount(8) syntax) of half of `bytes`, whole pages: sized from what the study at hand
// writes, so that the file does not fit whichever study the tests run (small or quick).
std::string half_of(std::uintmax_t bytes) { return std::to_string(4 * std::max<std::uintmax_t>(1, bytes / 4096 / 2)) + "k"; }

// The journal itself does not fit: the run stops at the failing append; after the file system
// grows, the printed command finishes the study.
TEST(RealDiskFull, JournalDoesNotFit) {
  const fs::path dir = scratch_dir();
  Tmpfs small(dir / "mnt", half_of(fs::file_size(complete_journal())));
  REQUIRE_TMPFS(small);
  const fs::path out = dir / "mnt" / "out.h5", journal = journal_of(out);
  // hmco refuses up front a study whose disk bound exceeds the free space...
  const Outcome refused = run(hmco_run(fast(), out), dir, "refused");
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("--ignore-resource-limits"));
  EXPECT_THAT(files_in(out.parent_path()), IsEmpty());
  // ...and told to go ahead meets the real ENOSPC.
  const Outcome o = run(hmco_run(fast(), out, {"--ignore-resource-limits"}), dir, "full");
  ASSERT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("No space left on device"));
  const std::int64_t saved = runs_said_safe(o.err);
  EXPECT_GT(saved, 0) << o.err;
  EXPECT_LT(saved, kRuns);
  EXPECT_EQ(journal_runs(journal), saved);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5.partial"));
  const std::string cmd = printed_resume_command(o.err);
  ASSERT_THAT(cmd, HasSubstr("--resume")) << o.err;
  ASSERT_TRUE(small.resize("16m"));
  const Outcome resumed = run_shell(cmd, dir, "resumed");
  ASSERT_TRUE(exited_cleanly(resumed));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr(std::to_string(saved) + " of 120 runs already done"));
  expect_identical(out, dir);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
}

// The journal fits, the result file built from it does not: every run is safe; the journal moved
// to a bigger disk resumes there.
TEST(RealDiskFull, JournalFitsButTheResultFileDoesNot) {
  const fs::path dir = scratch_dir();
  const auto pages = [](std::uintmax_t bytes) { return (bytes + 4095) / 4096; };
  const std::uintmax_t kib =
      4 * (pages(fs::file_size(complete_journal())) + 1 /* lock file */ + pages(fs::file_size(reference_result()) / 2));
  Tmpfs small(dir / "mnt", std::to_string(kib) + "k");
  REQUIRE_TMPFS(small);
  const fs::path out = dir / "mnt" / "out.h5", journal = journal_of(out);
  const Outcome o = run(hmco_run(fast(), out, {"--ignore-resource-limits"}), dir, "full");
  EXPECT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("No space left on device"));
  EXPECT_THAT(o.err, HasSubstr("all 120 runs are safe in " + journal.string()));
  EXPECT_THAT(printed_resume_command(o.err), HasSubstr("--resume"));
  EXPECT_EQ(journal_runs(journal), kRuns);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5.partial")) << "no .building, no .lock";
  const fs::path big = output_in(dir);
  fs::copy_file(journal, journal_of(big));
  fs::remove(journal);
  const Outcome resumed = run(hmco_run(fast(), big, {"--resume"}), dir, "resumed");
  ASSERT_TRUE(exited_cleanly(resumed));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("120 of 120 runs already done"));
  expect_identical(big, dir);
  EXPECT_THAT(files_in(big.parent_path()), ElementsAre("out.h5"));
  EXPECT_THAT(files_in(out.parent_path()), IsEmpty());
}

TEST(RealDiskFull, MergeOntoATinyFileSystemLeavesNothing) {
  const fs::path dir = scratch_dir(), input = reference_result();
  Tmpfs small(dir / "mnt", half_of(fs::file_size(input)));  // smaller than the merged file
  REQUIRE_TMPFS(small);
  const Outcome o = run({hmco::test::hmco_exe(), "merge", "-o", (dir / "mnt" / "m.h5").string(), input.string()}, dir, "merge");
  EXPECT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("No space left on device"));
  EXPECT_THAT(o.err, HasSubstr("nothing was written"));
  EXPECT_THAT(files_in(dir / "mnt"), IsEmpty());
  EXPECT_NO_THROW(results::read_results(input.string())) << "the input is unchanged";
}

}  // namespace
}  // namespace hmco::reliability
