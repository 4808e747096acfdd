// The `hmco simulate` file (rollout_file.hpp): both forms read back value for value, and written
// with the result file's safety — never replacing without overwrite, nothing left on failure.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "analysis/results/output_files.hpp"
#include "analysis/results/rollout_file.hpp"
#include "engine/scenarios/seesaw/seesaw_simulate.hpp"
#include "tests/analysis/scratch_dir.hpp"

namespace hmco::results {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Values that print with all 17 digits, a negative zero and the NaNs of t = 0.
SeesawRollout sample_rollout() {
  SeesawRollout r;
  for (int k = 0; k <= 4; ++k) {
    r.time.push_back(0.01 * k);
    r.angle.push_back(0.25 - 0.1 / 3 * k);
    r.rate.push_back(k == 2 ? -0.0 : -1.0 / (k + 3));
    r.torque.push_back(k == 0 ? 0.0 : 6.32 * k + 1e-300);
    r.zeta.push_back(k == 0 ? kNaN : 0.7071067811865476);
    r.reward.push_back(k == 0 ? kNaN : -std::exp(-k));
  }
  return r;
}

// Bitwise, so NaN equals NaN and −0 differs from +0.
void expect_same_bits(const std::vector<double>& got, const std::vector<double>& want, const char* what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  EXPECT_EQ(std::memcmp(got.data(), want.data(), want.size() * sizeof(double)), 0) << what;
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(RolloutFile, Hdf5RoundTrip) {
  const fs::path dir = testing::scratch_dir();
  const std::string path = (dir / "r.h5").string();
  const SeesawRollout r = sample_rollout();
  write_rollout_file(path, rollout_columns(r), false);

  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t time = H5Dopen2(file, "time", H5P_DEFAULT);
  EXPECT_GT(H5DSis_scale(time), 0);
  const std::pair<const char*, const std::vector<double>*> columns[] = {
      {"time", &r.time}, {"angle", &r.angle}, {"rate", &r.rate},
      {"torque", &r.torque}, {"zeta", &r.zeta}, {"reward", &r.reward}};
  const char* units[] = {"s", "rad", "rad/s", "N m", "1", "1"};
  for (int c = 0; c < 6; ++c) {
    const char* name = columns[c].first;
    int rank = 0;
    ASSERT_GE(H5LTget_dataset_ndims(file, name, &rank), 0) << name;
    EXPECT_EQ(rank, 1) << name;
    std::vector<double> values(columns[c].second->size());
    ASSERT_GE(H5LTread_dataset_double(file, name, values.data()), 0) << name;
    expect_same_bits(values, *columns[c].second, name);
    char text[32] = {};
    ASSERT_GE(H5LTget_attribute_string(file, name, "units", text), 0) << name;
    EXPECT_STREQ(text, units[c]) << name;
    if (c > 0) {
      const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
      EXPECT_GT(H5DSis_attached(ds, time, 0), 0) << name << " has `time` as its dimension scale";
      H5Dclose(ds);
    }
  }
  H5G_info_t info{};
  ASSERT_GE(H5Gget_info(file, &info), 0);
  EXPECT_EQ(info.nlinks, 6u);
  H5Dclose(time);
  H5Fclose(file);
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"r.h5"});  // no temporary file left
}

TEST(RolloutFile, CsvRoundTripAndTheSameTextAsStdout) {
  const fs::path dir = testing::scratch_dir();
  const SeesawRollout r = sample_rollout();
  write_rollout_file((dir / "r.csv").string(), rollout_columns(r), false);
  const std::string text = read_text(dir / "r.csv");

  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,angle_rad,rate_rad_s,torque_Nm,zeta,reward");
  std::vector<std::vector<double>> columns(6);
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string field;
    for (int c = 0; c < 6 && std::getline(fields, field, ','); ++c) columns[c].push_back(std::strtod(field.c_str(), nullptr));
  }
  expect_same_bits(columns[0], r.time, "time");
  expect_same_bits(columns[1], r.angle, "angle");
  expect_same_bits(columns[2], r.rate, "rate");
  expect_same_bits(columns[3], r.torque, "torque");
  for (std::size_t k = 0; k < r.zeta.size(); ++k) {  // NaN's sign and payload are not in the text
    EXPECT_EQ(std::isnan(columns[4][k]), std::isnan(r.zeta[k]));
    if (!std::isnan(r.zeta[k])) {
      EXPECT_EQ(columns[4][k], r.zeta[k]);
    }
    EXPECT_EQ(std::isnan(columns[5][k]), std::isnan(r.reward[k]));
    if (!std::isnan(r.reward[k])) {
      EXPECT_EQ(columns[5][k], r.reward[k]);
    }
  }

  const fs::path streamed = dir / "streamed.txt";
  std::FILE* out = std::fopen(streamed.c_str(), "wb");
  ASSERT_NE(out, nullptr);
  EXPECT_TRUE(write_rollout_csv(out, rollout_columns(r)));
  std::fclose(out);
  EXPECT_EQ(read_text(streamed), text);
}

TEST(RolloutFile, NeverReplacesWithoutOverwrite) {
  const fs::path dir = testing::scratch_dir();
  const SeesawRollout r = sample_rollout();
  for (const char* name : {"r.h5", "r.csv"}) {
    const fs::path path = dir / name;
    std::ofstream(path) << "old";
    EXPECT_THROW(write_rollout_file(path.string(), rollout_columns(r), false), UsageError) << name;
    EXPECT_EQ(read_text(path), "old") << name;
    write_rollout_file(path.string(), rollout_columns(r), true);
    EXPECT_NE(read_text(path), "old") << name;
  }
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"r.csv", "r.h5"}));
}

TEST(RolloutFile, AFailedWriteLeavesNoFile) {
  const fs::path dir = testing::scratch_dir();
  const std::string path = (dir / "r.h5").string();
  std::string seen;
  EXPECT_THROW(write_file_via(path, false,
                              [&](const std::string& temporary) {
                                seen = temporary;
                                EXPECT_FALSE(fs::exists(fs::symlink_status(temporary))) << "a fresh name";
                                std::ofstream(temporary) << "half a file";
                                throw std::runtime_error("disk full");
                              }),
               std::runtime_error);
  EXPECT_EQ(fs::path(seen).parent_path(), dir);
  EXPECT_TRUE(files_in(dir).empty());
  // The directory vanished: the message names the output.
  const std::string gone = (dir / "missing" / "r.h5").string();
  try {
    write_rollout_file(gone, rollout_columns(sample_rollout()), false);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(gone));
  }
  EXPECT_TRUE(files_in(dir).empty());
}

}  // namespace
}  // namespace hmco::results
