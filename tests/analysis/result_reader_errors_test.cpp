// read_results on hostile files: each failure is a FormatError naming the path and the problem.
// Structural edits are re-stamped with a valid checksum (a crafted file), so the schema checks
// behind the checksum are what is tested; the checksum itself is tested with raw byte damage.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>
#include <random>

#include "analysis/results/file_checksum.hpp"

#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_writer.hpp"
#include "tests/analysis/crafted_files.hpp"
#include "tests/analysis/sample_results.hpp"
#include "tests/analysis/scratch_dir.hpp"

namespace hmco::results {
namespace {

using ::testing::HasSubstr;

std::string format_error(const std::string& path) {
  try {
    read_results(path);
  } catch (const FormatError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "(no exception)";
}

std::string write_valid(const std::filesystem::path& dir) {
  const Study study = testing::sample_study();
  const std::string path = (dir / "valid.h5").string();
  ResultWriter writer(path, study, testing::sample_metadata());
  for (std::int64_t run = 0; run < study.num_runs(); ++run) writer.write(testing::sample_record(study, run));
  writer.finish(testing::sample_metadata());
  return path;
}

TEST(ResultReaderErrors, MissingFile) {
  const std::string path = (testing::scratch_dir() / "absent.h5").string();
  EXPECT_THAT(format_error(path), HasSubstr(path + ": no such file"));
}

TEST(ResultReaderErrors, NotHdf5) {
  const std::string path = (testing::scratch_dir() / "text.h5").string();
  std::ofstream(path) << "run,theta\n0,1.5\n";
  EXPECT_THAT(format_error(path), HasSubstr(path + ": not an hmco result file"));
}

TEST(ResultReaderErrors, Hdf5WithoutSchemaAttribute) {
  const std::string path = (testing::scratch_dir() / "plain.h5").string();
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_userblock(fcpl, kUserBlockBytes);
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Fclose(file), 0);
  H5Pclose(fcpl);
  const hid_t plain = H5Fcreate((path + ".plain").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Fclose(plain), 0);
  EXPECT_THAT(format_error(path + ".plain"), HasSubstr("without hmco's checksum block"));
  stamp_file_checksum(path);
  EXPECT_THAT(format_error(path), HasSubstr(path + ": not an hmco result file (root attribute 'hmco_schema_version' missing)"));
}

TEST(ResultReaderErrors, OtherSchemaVersion) {
  const std::string path = write_valid(testing::scratch_dir());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t a = H5Aopen(file, "hmco_schema_version", H5P_DEFAULT);
  ASSERT_GE(a, 0);
  const int version = 1;
  ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT, &version), 0);
  ASSERT_GE(H5Aclose(a), 0);
  ASSERT_GE(H5Fclose(file), 0);
  EXPECT_THAT(format_error(path), HasSubstr("checksum mismatch"));
  stamp_file_checksum(path);
  EXPECT_THAT(format_error(path), HasSubstr(path + ": hmco result schema version 1, this build reads versions 2 to 3"));
}

TEST(ResultReaderErrors, MissingVariable) {
  const std::string path = write_valid(testing::scratch_dir());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "theta", H5P_DEFAULT), 0);
  ASSERT_GE(H5Fclose(file), 0);
  stamp_file_checksum(path);
  EXPECT_THAT(format_error(path), HasSubstr(path + ": variable 'theta' missing"));
}

TEST(ResultReaderErrors, WrongShape) {
  const std::string path = write_valid(testing::scratch_dir());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "return_mean", H5P_DEFAULT), 0);
  const hsize_t dims[1] = {3};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t ds = H5Dcreate2(file, "return_mean", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  H5Dclose(ds);
  H5Sclose(space);
  ASSERT_GE(H5Fclose(file), 0);
  stamp_file_checksum(path);
  EXPECT_THAT(format_error(path), HasSubstr(path + ": variable 'return_mean' has shape (3), expected (12, 5)"));
}

// A scenario output's shape is (run) or (run, update), its list the root attribute scenario_outputs.
TEST(ResultReaderErrors, ScenarioOutputMissingOrOfAnotherShape) {
  const std::string path = write_valid(testing::scratch_dir());
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "level_final", H5P_DEFAULT), 0);
  ASSERT_GE(H5Fclose(file), 0);
  stamp_file_checksum(path);
  EXPECT_THAT(format_error(path), HasSubstr(path + ": variable 'level_final' (a scenario output) missing"));
  file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);  // zeta, listed first, is checked first
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "zeta", H5P_DEFAULT), 0);
  const hsize_t dims[1] = {3};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t ds = H5Dcreate2(file, "zeta", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  H5Dclose(ds);
  H5Sclose(space);
  ASSERT_GE(H5Fclose(file), 0);
  stamp_file_checksum(path);
  EXPECT_THAT(format_error(path),
              HasSubstr(path + ": scenario output 'zeta' has shape (3), expected (run) or (run, update)"));
}

// Replaces dataset `name` by one of `type` and shape `dims` holding `fill`, then re-stamps.
void replace_dataset(const std::string& path, const char* name, hid_t type, std::vector<hsize_t> dims) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, name, H5P_DEFAULT), 0);
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t ds = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  H5Dclose(ds);
  H5Sclose(space);
  ASSERT_GE(H5Fclose(file), 0);
  stamp_file_checksum(path);
}

TEST(ResultReaderErrors, WrongElementTypeOrShapeOfATrace) {
  const auto dir = testing::scratch_dir();
  std::string path = write_valid(dir);
  replace_dataset(path, "theta", H5T_STD_I32LE, {12, 5, 3});
  EXPECT_THAT(format_error(path), HasSubstr("variable 'theta' has the wrong element type"));
  std::filesystem::remove(path);
  path = write_valid(dir);
  replace_dataset(path, "theta", H5T_IEEE_F64LE, {8, 9, 1});
  EXPECT_THAT(format_error(path), HasSubstr("variable 'theta' has shape (8, 9, 1), expected (12, 5, 3)"));
}

// Impossible values in a run: each is named, none reaches a consumer.
TEST(ResultReaderErrors, ImpossibleRunValues) {
  const auto dir = testing::scratch_dir();
  struct Case {
    const char* name;
    hsize_t index;
    double value;
    const char* expected;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Case cases[] = {
      {"n_updates", 1, 2e9, "n_updates = 2000000000 outside [0, 4]"},
      {"n_updates", 1, -1, "n_updates = -1 outside [0, 4]"},
      {"status", 2, 7, "status' holds 7"},
      {"_nc4_non_coord_cell", 4, 3, "do not match the run index"},
      {"replicate", 4, 9, "do not match the run index"},
      {"theta_final", 0, nan, "theta_final"},
      {"theta_final", 3, inf, "theta_final"},
      {"theta", 2, nan, "theta is not finite"},
      {"n_steps", 6, -5, "negative count"},
  };
  for (const Case& c : cases) {
    const std::string path = write_valid(dir);
    ASSERT_NO_THROW(testing::overwrite_element(path, c.name, c.index, c.value));
    EXPECT_THAT(format_error(path), HasSubstr(c.expected)) << c.name << "[" << c.index << "] = " << c.value;
    std::filesystem::remove(path);
  }
}

// n_updates one past the run's last trace row: the trace and the count disagree.
TEST(ResultReaderErrors, NUpdatesPastTheTrace) {
  const auto dir = testing::scratch_dir();
  const Study study = testing::sample_study();
  const RunRecord r = testing::sample_record(study, 0);
  if (r.n_updates + 1 >= study.max_trace_rows()) GTEST_SKIP() << "the sample's run 0 uses every trace row";
  const std::string path = write_valid(dir);
  ASSERT_NO_THROW(testing::overwrite_element(path, "n_updates", 0, static_cast<double>(r.n_updates + 1)));
  EXPECT_THAT(format_error(path), HasSubstr("run 0:"));
}

// Any changed byte outside the zero padding of the checksum block is caught before HDF5 parses it.
TEST(ResultReaderErrors, EveryByteFlipIsAFormatError) {
  const auto dir = testing::scratch_dir();
  const std::string good = write_valid(dir);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::mt19937_64 rng(12345);
  const std::string flipped = (dir / "flipped.h5").string();
  for (int trial = 0; trial < 300; ++trial) {
    std::string damaged = bytes;
    const std::size_t at = rng() % damaged.size();
    damaged[at] = static_cast<char>(damaged[at] ^ static_cast<char>(1 + rng() % 255));
    std::ofstream(flipped, std::ios::binary | std::ios::trunc) << damaged;
    EXPECT_THAT(format_error(flipped), ::testing::AnyOf(HasSubstr("checksum"), HasSubstr("damaged"),
                                                         HasSubstr("not an hmco result file")))
        << "byte " << at;
  }
  for (std::size_t keep : {std::size_t{0}, std::size_t{100}, kUserBlockBytes, bytes.size() / 2, bytes.size() - 1}) {
    std::ofstream(flipped, std::ios::binary | std::ios::trunc) << bytes.substr(0, keep);
    EXPECT_NE(format_error(flipped), "(no exception)") << "truncated to " << keep;
  }
  std::ofstream(flipped, std::ios::binary | std::ios::trunc) << bytes << "extra";
  EXPECT_THAT(format_error(flipped), HasSubstr("truncated or appended to"));
}

TEST(ResultReaderErrors, AJournalIsNotAResultFile) {
  const std::string path = (testing::scratch_dir() / "out.h5.partial").string();
  std::ofstream(path, std::ios::binary) << "HMCOJRNL" << std::string(40, '\0');
  EXPECT_THAT(format_error(path), HasSubstr("journal of an unfinished `hmco run`"));
}

TEST(ResultReaderErrors, ValidFileReads) {
  const std::string path = write_valid(testing::scratch_dir());
  EXPECT_NO_THROW(read_results(path));
}

}  // namespace
}  // namespace hmco::results
