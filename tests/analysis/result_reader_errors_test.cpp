// read_results on hostile files: each failure is a FormatError naming the path and the problem.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_writer.hpp"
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
  EXPECT_THAT(format_error(path), HasSubstr(path + ": not an HDF5 file"));
}

TEST(ResultReaderErrors, Hdf5WithoutSchemaAttribute) {
  const std::string path = (testing::scratch_dir() / "plain.h5").string();
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Fclose(file), 0);
  EXPECT_THAT(format_error(path), HasSubstr(path + ": not an hmco result file (root attribute 'hmco_schema_version' missing)"));
}

TEST(ResultReaderErrors, OtherSchemaVersion) {
  const std::string path = write_valid(testing::scratch_dir());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t a = H5Aopen(file, "hmco_schema_version", H5P_DEFAULT);
  ASSERT_GE(a, 0);
  const int version = 2;
  ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT, &version), 0);
  ASSERT_GE(H5Aclose(a), 0);
  ASSERT_GE(H5Fclose(file), 0);
  EXPECT_THAT(format_error(path), HasSubstr(path + ": hmco result schema version 2, this build reads version 1"));
}

TEST(ResultReaderErrors, MissingVariable) {
  const std::string path = write_valid(testing::scratch_dir());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "theta", H5P_DEFAULT), 0);
  ASSERT_GE(H5Fclose(file), 0);
  EXPECT_THAT(format_error(path), HasSubstr(path + ": variable 'theta' missing"));
}

TEST(ResultReaderErrors, WrongShape) {
  const std::string path = write_valid(testing::scratch_dir());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "zeta", H5P_DEFAULT), 0);
  const hsize_t dims[1] = {3};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t ds = H5Dcreate2(file, "zeta", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  H5Dclose(ds);
  H5Sclose(space);
  ASSERT_GE(H5Fclose(file), 0);
  EXPECT_THAT(format_error(path), HasSubstr(path + ": variable 'zeta' has shape (3), expected (12, 5)"));
}

TEST(ResultReaderErrors, ValidFileReads) {
  const std::string path = write_valid(testing::scratch_dir());
  EXPECT_NO_THROW(read_results(path));
}

}  // namespace
}  // namespace hmco::results
