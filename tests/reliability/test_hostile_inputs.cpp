// Hostile inputs: a diverging study (numerical faults), damaged or foreign result files given to
// read_results, and bad study configs given to `hmco run`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>

#include "analysis/results/file_checksum.hpp"
#include "tests/reliability/study_fixtures.hpp"
#include "tests/test_paths.hpp"

namespace hmco::reliability {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

TEST(NumericalFaults, DivergingStudyFinishesWithDivergedRunsAndFinitePrefixes) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  const Outcome o = run(hmco_run(fast(), out, {"--set", "learning.alpha0=1e6", "--set", "learning.alpha_schedule=constant",
                                               "--set", "study.replicates=10"}),
                        dir, "diverge");
  ASSERT_EQ(o.code, 0) << o.err;
  const results::ResultFile f = results::read_results(out.string());
  std::int64_t diverged = 0;
  for (std::int64_t r = 0; r < f.runs; ++r) {
    ASSERT_NE(f.status[r], Status::kPending);
    if (f.status[r] != Status::kDiverged) continue;
    ++diverged;
    const std::int64_t rows = f.n_updates[r] + 1;
    for (std::int64_t u = 0; u < f.updates; ++u)
      for (std::int64_t p = 0; p < f.params; ++p) {
        const double theta = f.theta_at(r, u, p);
        EXPECT_EQ(u < rows ? std::isfinite(theta) : std::isnan(theta), true) << "run " << r << " update " << u;
      }
    for (std::int64_t p = 0; p < f.params; ++p) {
      EXPECT_TRUE(std::isfinite(f.theta_final[r * f.params + p]));
      EXPECT_EQ(f.theta_final[r * f.params + p], f.theta_at(r, rows - 1, p)) << "theta_final = last finite row";
    }
  }
  EXPECT_EQ(diverged, f.runs) << "alpha0 = 1e6 with a constant schedule should blow up every run";
}

// read_results on `path`: the FormatError message, or what went wrong instead.
std::string format_error(const fs::path& path, bool verify_checksum = true) {
  try {
    results::ReadOptions options;
    options.verify_checksum = verify_checksum;
    results::read_results(path.string(), options);
  } catch (const results::FormatError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "(no exception)";
}

void expect_format_error(const fs::path& path, const std::string& needle = "", bool verify_checksum = true) {
  const std::string e = format_error(path, verify_checksum);
  EXPECT_THAT(e, HasSubstr(path.string() + ": ")) << e;
  EXPECT_THAT(e, Not(HasSubstr("wrong exception type"))) << e;
  EXPECT_NE(e, "(no exception)") << path;
  if (!needle.empty()) {
    EXPECT_THAT(e, HasSubstr(needle));
  }
}

class HostileFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = scratch_dir();
    good = dir / "good.h5";
    fs::copy_file(reference_result(), good);
  }
  fs::path copy(const std::string& name) {
    const fs::path p = dir / name;
    fs::copy_file(good, p);
    return p;
  }
  fs::path dir, good;
};

TEST_F(HostileFiles, TruncatedFilesAreFormatErrors) {
  const auto size = fs::file_size(good);
  int tried = 0;
  for (const double share : {0.0, 0.001, 0.01, 0.1, 0.5, 0.9, 0.99, 0.9999}) {
    const fs::path cut = copy("cut_" + std::to_string(tried++) + ".h5");
    fs::resize_file(cut, static_cast<std::uintmax_t>(share * static_cast<double>(size)));
    SCOPED_TRACE("truncated to " + std::to_string(share));
    expect_format_error(cut);
  }
  const fs::path longer = copy("longer.h5");
  std::ofstream(longer, std::ios::app) << "appended";
  expect_format_error(longer, "bytes but was written with");
}

TEST_F(HostileFiles, AnyChangedByteIsAChecksumError) {
  const auto size = static_cast<std::int64_t>(fs::file_size(good));
  for (const std::int64_t at : {std::int64_t{0}, std::int64_t{20}, std::int64_t{600}, size / 3, size / 2, size - 1}) {
    const fs::path changed = copy("changed_" + std::to_string(at) + ".h5");
    std::fstream f(changed, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(at);
    const char c = static_cast<char>(f.get() ^ 0x01);
    f.seekp(at);
    f.put(c);
    f.close();
    SCOPED_TRACE("byte " + std::to_string(at));
    expect_format_error(changed);
  }
}

// A variable deleted with HDF5 and the checksum stamped again: the structural checks still catch it.
TEST_F(HostileFiles, MissingVariablesAreNamed) {
  for (const char* variable : {"grad", "status", "_nc4_non_coord_cell", "param_name", "run"}) {
    const fs::path mutilated = copy(std::string("no_") + variable + ".h5");
    const hid_t f = H5Fopen(mutilated.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, variable, H5P_DEFAULT), 0);
    ASSERT_GE(H5Fclose(f), 0);
    expect_format_error(mutilated, "the file was damaged or modified after hmco wrote it");
    results::stamp_file_checksum(mutilated.string());
    expect_format_error(mutilated, "missing");
  }
}

TEST_F(HostileFiles, ForeignFilesAndJournalsAreNamed) {
  // A file of another program: HDF5 with an unrelated dataset and no checksum block.
  const fs::path foreign = dir / "foreign.h5";
  const hid_t f = H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = 4;
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  H5Dclose(H5Dcreate2(f, "temperature", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Sclose(space);
  H5Fclose(f);
  expect_format_error(foreign, "not an hmco result file");
  expect_format_error(foreign, "not an hmco result file", /*verify_checksum=*/false);
  std::ofstream(dir / "text.h5") << "plain text\n";
  expect_format_error(dir / "text.h5", "not an hmco result file");
  // A run journal is not a result file.
  fs::copy_file(complete_journal(), dir / "out.h5.partial");
  expect_format_error(dir / "out.h5.partial", "the journal of an unfinished `hmco run`");
}

// Bad study configs given to `hmco run`: exit 2, a message naming the problem, no file created.
TEST(HostileConfigs, RejectedBeforeAnyWork) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  const std::string good = read_text(small_study().toml);
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {replace("gamma = 0.85", "gamma = 1.0"), "learning.gamma"},
      {replace("gamma = 0.85", "gamma = nan"), "learning.gamma"},
      {replace("gamma = 0.85", "gamma = \"high\""), "learning.gamma"},
      {replace("sigma = 0.1", "sigma = -0.1"), "sigma"},
      {replace("horizon = ", "horizon = 0  # was "), "scenario.horizon"},
      {replace("n_min = 10", "n_min = 1000"), "n_min"},
      {replace("[learning]", "[learning]\nunknown_key = 3"), "unknown_key"},
      {replace("\"scenario.start\" = [\"fixed\", \"random\"]", "\"scenario.start\" = []"), "scenario.start"},
      {replace("[study]", "[study"), ""},
      {std::string("\x00\xff\xfe garbage", 12), ""},
  };
  int index = 0;
  for (const auto& [text, needle] : cases) {
    const fs::path study = dir / ("bad_" + std::to_string(index++) + ".toml");
    std::ofstream(study, std::ios::binary) << text;
    const Outcome o = run({hmco::test::hmco_exe(), "run", study.string(), "-o", out.string(), "-q"}, dir, "bad");
    EXPECT_TRUE(exited_cleanly(o));
    EXPECT_EQ(o.code, 2) << study << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr("hmco run: ")) << study;
    if (!needle.empty()) {
      EXPECT_THAT(o.err, HasSubstr(needle)) << study << ": " << o.err;
    }
    EXPECT_THAT(files_in(out.parent_path()), IsEmpty()) << study;
  }
  const Outcome bad_set = run(hmco_run(fast(), out, {"--set", "learning.gamma=2"}), dir, "bad_set");
  EXPECT_EQ(bad_set.code, 2);
  EXPECT_THAT(bad_set.err, HasSubstr("learning.gamma"));
  EXPECT_THAT(files_in(out.parent_path()), IsEmpty());
}

}  // namespace
}  // namespace hmco::reliability
