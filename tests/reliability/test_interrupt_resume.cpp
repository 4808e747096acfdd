// Interrupt a running `hmco run` (SIGINT, SIGTERM, a second SIGINT, SIGKILL, SIGKILL of a resume),
// resume it, and check the result is bit-identical, variable for variable, to an uninterrupted run,
// with nothing but the result file left. Progress is read from the journal with scan_journal.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/reliability/mid_study.hpp"

namespace hmco::reliability {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

std::string runs_done_text(std::int64_t done, std::int64_t runs) {
  return std::to_string(done) + " of " + std::to_string(runs) + " runs already done";
}

// The study was caught mid-run; otherwise the test cannot say anything (skipped, not failed, if
// even the slowest pace ended before the signal).
#define REQUIRE_CAUGHT(attempt)                                                                  \
  if (!(attempt)) GTEST_SKIP() << "every pace of the study ended before the test could act on it"; \
  ASSERT_GE((attempt)->seen, 0) << "the study failed on its own:\n" << (attempt)->outcome.err

class SignalMidStudy : public ::testing::TestWithParam<int> {};

TEST_P(SignalMidStudy, Exits130KeepsTheJournalAndThePrintedCommandResumesToTheSameFile) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  const auto attempt = interrupt_mid_study(dir, out, [&](Child& c) { c.signal(GetParam()); });
  REQUIRE_CAUGHT(attempt);
  const Outcome& o = attempt->outcome;
  const std::int64_t runs = attempt->pace.study.runs;
  ASSERT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 130) << o.err;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(journal));
  const std::int64_t saved = journal_runs(journal);
  EXPECT_GE(saved, attempt->seen) << "runs seen in the journal before the signal were lost";
  if (saved < runs) {
    EXPECT_THAT(o.err, HasSubstr("interrupted after " + std::to_string(saved) + " of " + std::to_string(runs) + " runs"));
  } else {  // the signal came while the result file was written from the complete journal
    EXPECT_THAT(o.err, HasSubstr("interrupted while writing"));
  }
  // The printed command, run as printed, finishes the study.
  const std::string cmd = printed_resume_command(o.err);
  ASSERT_THAT(cmd, HasSubstr("--resume")) << o.err;
  EXPECT_THAT(cmd, HasSubstr("-o " + out.string()));
  const Outcome resumed = run_shell(cmd, dir, "resumed");
  ASSERT_TRUE(exited_cleanly(resumed));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr(runs_done_text(saved, runs)));
  expect_identical(out, dir, attempt->pace.study);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
}

INSTANTIATE_TEST_SUITE_P(Signals, SignalMidStudy, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return info.param == SIGINT ? "SIGINT" : "SIGTERM"; });

TEST(Interrupt, SecondSigintExitsAtOnceLeavingAResumableJournal) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  // The second signal must come after the first was delivered (two pending SIGINTs are one) and
  // before the clean stop it started is over; when the clean stop wins (it says "interrupted
  // after"), try again.
  std::optional<Attempt> attempt;
  for (int tries = 0; tries < 6; ++tries) {
    attempt = interrupt_mid_study(dir, out, [&](Child& c) {
      c.signal(SIGINT);
      for (int i = 0; i < 10000 && signal_pending(c.pid(), SIGINT); ++i) sleep_ms(0);
      c.signal(SIGINT);
    });
    if (!attempt || attempt->outcome.err.find("interrupted after") == std::string::npos) break;
  }
  REQUIRE_CAUGHT(attempt);
  const Outcome& o = attempt->outcome;
  ASSERT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 130) << o.err;
  if (o.err.find("interrupted after") != std::string::npos)
    GTEST_SKIP() << "the clean stop of the first SIGINT always ended before the second arrived";
  EXPECT_THAT(o.err, Not(HasSubstr("resume with")));  // _Exit: nothing more is done or said
  EXPECT_FALSE(fs::exists(out));
  const std::int64_t saved = journal_runs(journal);
  EXPECT_GE(saved, attempt->seen);
  const Outcome resumed = run(hmco_run(attempt->pace, out, {"--resume"}), dir, "resumed");
  ASSERT_TRUE(exited_cleanly(resumed));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr(runs_done_text(saved, attempt->pace.study.runs)));
  expect_identical(out, dir, attempt->pace.study);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
}

TEST(Interrupt, SigkillThenResumeEqualsUninterrupted) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  const auto attempt = interrupt_mid_study(dir, out, [&](Child& c) { c.signal(SIGKILL); });
  REQUIRE_CAUGHT(attempt);
  EXPECT_EQ(attempt->outcome.code, 128 + SIGKILL);
  EXPECT_FALSE(fs::exists(out));
  const std::int64_t saved = journal_runs(journal);
  EXPECT_GE(saved, attempt->seen) << "a killed run keeps every run it appended";
  const Outcome resumed = run(hmco_run(attempt->pace, out, {"--resume"}), dir, "resumed");
  ASSERT_TRUE(exited_cleanly(resumed));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr(runs_done_text(saved, attempt->pace.study.runs)));
  expect_identical(out, dir, attempt->pace.study);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5")) << "the dead run's lock file is cleaned up";
}

TEST(Interrupt, SigkillDuringResumeThenResumeAgain) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  const auto kill_it = [](Child& c) { c.signal(SIGKILL); };
  for (const Pace& pace : steady_paces()) {
    remove_output(out);
    const auto first = act_when_journal_holds(pace, hmco_run(pace, out), dir, journal, 20, kill_it, "first");
    if (!first) continue;
    ASSERT_GE(first->seen, 0) << first->outcome.err;
    const std::int64_t saved = journal_runs(journal);
    const auto second =
        act_when_journal_holds(pace, hmco_run(pace, out, {"--resume"}), dir, journal, saved + 20, kill_it, "resume1");
    if (!second) continue;
    ASSERT_GE(second->seen, 0) << second->outcome.err;
    EXPECT_THAT(read_text(dir / "resume1.err"), HasSubstr(runs_done_text(saved, pace.study.runs)));
    const std::int64_t saved_again = journal_runs(journal);
    EXPECT_GE(saved_again, second->seen);
    const Outcome resumed = run(hmco_run(pace, out, {"--resume"}), dir, "resume2");
    ASSERT_TRUE(exited_cleanly(resumed));
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_THAT(resumed.err, HasSubstr(runs_done_text(saved_again, pace.study.runs)));
    expect_identical(out, dir, pace.study);
    EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
    return;
  }
  GTEST_SKIP() << "every pace of the study ended before the test could kill it";
}

}  // namespace
}  // namespace hmco::reliability
