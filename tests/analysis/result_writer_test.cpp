// ResultWriter failure modes: missing runs, unfinished writers, bad records, bad studies, bad paths.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_writer.hpp"
#include "tests/analysis/sample_results.hpp"
#include "tests/analysis/scratch_dir.hpp"

namespace hmco::results {
namespace {

using ::testing::HasSubstr;
using testing::sample_record;
using testing::sample_study;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(ResultWriter, FinishWithMissingRunThrowsAndKeepsOnlyPartial) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = (dir / "out.h5").string();
  {
    ResultWriter writer(path, study, testing::sample_metadata());
    for (std::int64_t run = 0; run < study.num_runs(); ++run)
      if (run != 5) writer.write(sample_record(study, run));
    const std::string what = message_of([&] { writer.finish(testing::sample_metadata()); });
    EXPECT_THAT(what, HasSubstr("1 of 12 runs missing"));
    EXPECT_THAT(what, HasSubstr("run 5"));
    EXPECT_THAT(what, HasSubstr(path + ".partial"));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  ASSERT_TRUE(std::filesystem::exists(path + ".partial"));
  // Every run handed over is in the partial file; the missing one is pending.
  const ResultFile f = read_results(path + ".partial");
  EXPECT_EQ(f.status[5], Status::kPending);
  EXPECT_EQ(f.status[4], sample_record(study, 4).status);
  EXPECT_EQ(f.theta_at(11, 0, 0), 1100.5);
}

TEST(ResultWriter, DestroyedUnfinishedWriterLeavesPartialWithBufferedRuns) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = (dir / "out.h5").string();
  {
    ResultWriter writer(path, study, testing::sample_metadata());
    writer.write(sample_record(study, 3));  // an incomplete block: stays buffered
    EXPECT_EQ(writer.runs_received(), 1);
    EXPECT_EQ(writer.runs_written(), 0);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  const ResultFile f = read_results(path + ".partial");
  EXPECT_EQ(f.status[3], Status::kConverged);
  EXPECT_EQ(f.status[2], Status::kPending);
  EXPECT_EQ(f.theta_at(3, 3, 2), 332.5);
}

TEST(ResultWriter, CompleteBlocksAreWrittenWithoutFlush) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  ResultWriter writer((dir / "out.h5").string(), study, testing::sample_metadata());
  // The sample's block (chunk) holds every one of its 12 runs: nothing is written until the last.
  for (std::int64_t run = 11; run >= 1; --run) writer.write(sample_record(study, run));
  EXPECT_EQ(writer.runs_written(), 0);
  writer.write(sample_record(study, 0));
  EXPECT_EQ(writer.runs_written(), 12);
}

TEST(ResultWriter, RejectsInconsistentRecords) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  ResultWriter writer((dir / "out.h5").string(), study, testing::sample_metadata());
  writer.write(sample_record(study, 0));
  EXPECT_THROW(writer.write(sample_record(study, 0)), std::invalid_argument);  // twice
  RunRecord bad = sample_record(study, 1);
  bad.theta.pop_back();
  EXPECT_THAT(message_of([&] { writer.write(bad); }), HasSubstr("run 1: theta has"));
  bad = sample_record(study, 1);
  bad.spec.run = 12;
  EXPECT_THROW(writer.write(bad), std::invalid_argument);
  bad = sample_record(study, 1);
  bad.spec.cell = 2;
  EXPECT_THROW(writer.write(bad), std::invalid_argument);
  bad = sample_record(study, 1);
  bad.episode_returns.resize(9, 0.0);
  EXPECT_THROW(writer.write(bad), std::invalid_argument);
  bad = sample_record(study, 1);
  bad.status = Status::kPending;
  EXPECT_THROW(writer.write(bad), std::invalid_argument);
  writer.write(sample_record(study, 1));  // the good one still goes in
  EXPECT_EQ(writer.runs_received(), 2);
}

TEST(ResultWriter, RejectsSweepAxisWithReservedName) {
  Study study = sample_study();
  study.axes[0].variable = "theta";
  const auto dir = testing::scratch_dir();
  EXPECT_THAT(message_of([&] { ResultWriter((dir / "out.h5").string(), study, testing::sample_metadata()); }),
              HasSubstr("reserved"));
}

TEST(ResultWriter, UnwritablePathThrowsWithPath) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = (dir / "no_such_dir" / "out.h5").string();
  const std::string what = message_of([&] { ResultWriter(path, study, testing::sample_metadata()); });
  EXPECT_THAT(what, HasSubstr(path + ".partial"));
  EXPECT_THAT(what, HasSubstr("cannot create"));
}

}  // namespace
}  // namespace hmco::results
