// ResultWriter failure modes: missing runs, unfinished writers, bad records, bad studies, bad paths.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <hdf5.h>

#include <filesystem>
#include <fstream>

#include "analysis/results/file_checksum.hpp"
#include "analysis/results/reserved_names.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/schema.hpp"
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

TEST(ResultWriter, FinishWithMissingRunThrowsAndLeavesNoFile) {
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
    EXPECT_THAT(what, HasSubstr(path));
  }
  // The runs live in the caller's journal; a result file is either complete or absent.
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(ResultWriter, DestroyedUnfinishedWriterDeletesItsFile) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = (dir / "out.h5").string();
  {
    ResultWriter writer(path, study, testing::sample_metadata());
    writer.write(sample_record(study, 3));
    EXPECT_EQ(writer.runs_received(), 1);
    EXPECT_TRUE(std::filesystem::exists(path));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(ResultWriter, SnapshotKeepsMissingRunsPending) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = (dir / "out.h5").string();
  ResultWriter writer(path, study, testing::sample_metadata());
  writer.write(sample_record(study, 3));
  writer.finish(testing::sample_metadata(), /*allow_missing=*/true);
  const ResultFile f = read_results(path);
  EXPECT_EQ(f.status[3], Status::kConverged);
  EXPECT_EQ(f.status[2], Status::kPending);
  EXPECT_EQ(f.theta_at(3, 3, 2), 332.5);
}

TEST(ResultWriter, NeverReplacesAnExistingFile) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = (dir / "out.h5").string();
  std::ofstream(path) << "precious";
  EXPECT_THAT(message_of([&] { ResultWriter(path, study, testing::sample_metadata()); }), HasSubstr("cannot create"));
  std::ifstream in(path);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "precious");
}

TEST(ResultWriter, EveryChunkedDatasetHasFletcher32AndTheFileItsChecksum) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = (dir / "out.h5").string();
  ResultWriter writer(path, study, testing::sample_metadata());
  for (std::int64_t run = 0; run < study.num_runs(); ++run) writer.write(sample_record(study, run));
  writer.finish(testing::sample_metadata());
  EXPECT_NO_THROW(verify_file_checksum(path));
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  int chunked = 0;
  for (const RunVariable& v : kRunVariables) {
    const hid_t ds = H5Dopen2(file, std::string(v.h5_name).c_str(), H5P_DEFAULT);
    ASSERT_GE(ds, 0) << v.name;
    const hid_t dcpl = H5Dget_create_plist(ds);
    ASSERT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED) << v.name;
    ++chunked;
    bool fletcher = false;
    for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
      unsigned flags = 0;
      std::size_t n = 0;
      fletcher = fletcher || H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &n, nullptr, 0, nullptr, nullptr) ==
                                 H5Z_FILTER_FLETCHER32;
    }
    EXPECT_TRUE(fletcher) << v.name;
    H5Pclose(dcpl);
    H5Dclose(ds);
  }
  EXPECT_EQ(chunked, static_cast<int>(kRunVariables.size()));
  H5Fclose(file);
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
  const auto dir = testing::scratch_dir();
  for (std::string_view name : kReservedNames) {
    Study study = sample_study();
    study.axes[0].variable = std::string(name);
    EXPECT_THAT(message_of([&] { ResultWriter((dir / "out.h5").string(), study, testing::sample_metadata()); }),
                HasSubstr("reserved"))
        << name;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(ResultWriter, UnwritablePathThrowsWithPath) {
  const Study study = sample_study();
  const auto dir = testing::scratch_dir();
  const std::string path = (dir / "no_such_dir" / "out.h5").string();
  const std::string what = message_of([&] { ResultWriter(path, study, testing::sample_metadata()); });
  EXPECT_THAT(what, HasSubstr(path));
  EXPECT_THAT(what, HasSubstr("cannot create"));
}

}  // namespace
}  // namespace hmco::results
