// Other processes touching an output while `hmco run` writes it: a second writer (`hmco run
// --overwrite`, `hmco run --resume`, `hmco merge -o`) is refused naming the owner, and the owner
// finishes with an intact, unchanged result; readers (`hmco summarize OUT.h5.partial`,
// results::scan_journal) see a consistent, growing prefix of finished runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <regex>

#include "tests/reliability/mid_study.hpp"
#include "tests/test_paths.hpp"

namespace hmco::reliability {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The result of a finished run is intact: read_results (checksum and every check) and summarize
// accept it, and it equals the uninterrupted run.
void expect_intact_result(const fs::path& out, const fs::path& dir, const Study& study) {
  EXPECT_NO_THROW(results::read_results(out.string()));
  const Outcome summary = run({hmco::test::hmco_exe(), "summarize", out.string()}, dir, "summarize_final");
  EXPECT_EQ(summary.code, 0) << summary.err;
  expect_identical(out, dir, study);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
}

struct Contender {
  const char* name;
  std::vector<std::string> (*argv)(const Pace& pace, const fs::path& out);
};

const Contender kContenders[] = {
    {"RunOverwrite", [](const Pace& pace, const fs::path& out) { return hmco_run(pace, out, {"--overwrite"}); }},
    {"RunResume", [](const Pace& pace, const fs::path& out) { return hmco_run(pace, out, {"--resume"}); }},
    {"Merge", [](const Pace&, const fs::path& out) {
       return std::vector<std::string>{hmco::test::hmco_exe(), "merge", "-o", out.string(), reference_result().string()};
     }},
};

void PrintTo(const Contender& c, std::ostream* os) { *os << c.name; }

class SecondWriter : public ::testing::TestWithParam<Contender> {};

TEST_P(SecondWriter, IsRefusedNamingTheOwnerWhoFinishesIntact) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  reference_result();  // before the first run starts, so the merge contender does not wait for it
  for (const Pace& pace : steady_paces()) {
    remove_output(out);
    Child first(hmco_run(pace, out), dir, "first");
    // Once the journal holds a run, the first owns the output (the lock comes before the journal).
    const bool started = wait_for_journal_runs(journal, 1, first);
    const Outcome second = started ? run(GetParam().argv(pace, out), dir, "second") : Outcome{};
    const bool overlapped = started && first.running();  // the second ran entirely while the first did
    const Outcome o = first.wait();
    ASSERT_TRUE(exited_cleanly(o));
    ASSERT_EQ(o.code, 0) << o.err;
    if (!overlapped) continue;  // the first ended too soon to tell: slower pace
    ASSERT_TRUE(exited_cleanly(second));
    EXPECT_EQ(second.code, 2) << second.err;
    EXPECT_THAT(second.err, HasSubstr("is in use by process " + std::to_string(first.pid())));
    EXPECT_THAT(second.err, HasSubstr(std::string(hmco::test::hmco_exe()) + " run"));  // and its command line
    expect_intact_result(out, dir, pace.study);
    return;
  }
  GTEST_SKIP() << "every pace of the study ended before the second writer could start";
}

INSTANTIATE_TEST_SUITE_P(Contenders, SecondWriter, ::testing::ValuesIn(kContenders),
                         [](const auto& info) { return std::string(info.param.name); });

// "k/N runs finished" from `hmco summarize`; −1 if absent.
std::int64_t summarized_runs(const std::string& text, std::int64_t runs) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("(\\d+)/" + std::to_string(runs) + " runs finished"))) return -1;
  return std::stoll(m[1]);
}

// While the study runs: scan_journal (this process) and `hmco summarize OUT.h5.partial` (a child)
// over and over. Every scan sees a prefix that only grows, a run's record never moves, and the
// only possible problem is an append still in progress at the end; every summarize exits 0 with
// a non-decreasing run count.
TEST(ReadWhileWriting, ScanAndSummarizeOfTheJournalSeeAGrowingConsistentPrefix) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  for (const Pace& pace : steady_paces()) {
    remove_output(out);
    const std::int64_t runs = pace.study.runs;
    Child writer(hmco_run(pace, out, {}, "0.2"), dir, "writer");
    if (!wait_for_journal_runs(journal, 1, writer)) {
      ASSERT_EQ(writer.wait().code, 0);
      continue;
    }
    std::int64_t last_scan = 0, last_summary = 0, summaries_mid_study = 0, scans = 0;
    std::map<std::int64_t, std::int64_t> offset_of;  // run → offset, as first seen
    bool summarize_works = true;
    while (writer.running() && !::testing::Test::HasFatalFailure()) {
      try {
        const results::JournalScan scan = results::scan_journal(journal.string());
        ++scans;
        EXPECT_GE(scan.runs_done, last_scan);
        last_scan = scan.runs_done;
        if (!scan.tail_problem.empty()) {
          EXPECT_THAT(scan.tail_problem, HasSubstr("the file ends inside a record"));
        }
        std::map<std::int64_t, std::int64_t> now;  // run → offset in this scan
        for (const results::RunOffset& r : scan.records) {
          EXPECT_TRUE(r.run >= 0 && r.run < runs) << "run " << r.run;
          now.emplace(r.run, r.offset);
        }
        for (const auto& [run, at] : offset_of) {
          EXPECT_EQ(now.count(run), 1u) << "run " << run << " vanished from the journal";
        }
        for (const auto& [run, at] : now) {
          const auto [it, fresh] = offset_of.emplace(run, at);
          if (!fresh) {
            EXPECT_EQ(it->second, at) << "run " << run << " moved";
          }
        }
      } catch (const results::FormatError& e) {
        EXPECT_FALSE(fs::exists(journal)) << "scan failed while the journal exists: " << e.what();
      }
      if (!summarize_works) continue;
      const Outcome s = run({hmco::test::hmco_exe(), "summarize", journal.string()}, dir, "summarize");
      if (s.code != 0 && !fs::exists(journal)) break;  // finished and the journal deleted meanwhile
      const std::int64_t k = summarized_runs(s.out, runs);
      EXPECT_EQ(s.code, 0) << s.err;
      EXPECT_GE(k, last_summary) << s.out;
      summarize_works = s.code == 0 && k >= 0;
      last_summary = std::max(last_summary, k);
      summaries_mid_study += k >= 0 && k < runs;
    }
    const Outcome o = writer.wait();
    ASSERT_TRUE(exited_cleanly(o));
    ASSERT_EQ(o.code, 0) << o.err;
    if (summarize_works && summaries_mid_study == 0) continue;  // ended too soon to tell: slower pace
    EXPECT_GT(scans, 0);
    expect_identical(out, dir, pace.study);
    return;
  }
  GTEST_SKIP() << "every pace of the study ended before `hmco summarize` could read its journal";
}

}  // namespace
}  // namespace hmco::reliability
