// I/O faults (unwritable path, existing output, disk full — injected and, as root, a real full
// tmpfs), numerical faults (a diverging study) and hostile result files, each checked for its
// message, exit code and the state of the files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/mount.h>

#include <cmath>

#include "tests/reliability/child_process.hpp"

namespace hmco::reliability {
namespace {

using ::testing::HasSubstr;

fs::path reference(const fs::path&) { return reference_result(); }

TEST(IoFaults, OutputUnderAFileIsACleanFailure) {
  const fs::path dir = scratch_dir();
  std::ofstream(dir / "plain") << "x";
  const fs::path out = dir / "plain" / "out.h5";
  const Outcome o = run(hmco_run(out.string()), dir, "run");
  EXPECT_EQ(o.code, 1);
  EXPECT_THAT(o.err, HasSubstr("cannot create the result file"));
  EXPECT_THAT(o.err, HasSubstr(out.string() + ".partial"));
}

TEST(IoFaults, MissingOutputDirectoryIsACleanFailure) {
  const fs::path dir = scratch_dir(), out = dir / "no" / "such" / "dir" / "out.h5";
  const Outcome o = run(hmco_run(out.string()), dir, "run");
  EXPECT_EQ(o.code, 1);
  EXPECT_THAT(o.err, HasSubstr("cannot create the result file"));
  EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST(IoFaults, ExistingOutputIsRefusedUnlessOverwrite) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  std::ofstream(out) << "precious";
  Outcome o = run(hmco_run(out.string()), dir, "refused");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr(out.string() + " exists; pass --overwrite to replace it"));
  EXPECT_EQ(read_text(out), "precious");
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  o = run(hmco_run(out.string(), {"--resume"}), dir, "refused_resume");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(read_text(out), "precious");
  o = run(hmco_run(out.string(), {"--overwrite"}), dir, "overwrite");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(done_runs(out), 120);
}

TEST(IoFaults, InjectedDiskFullKeepsAResumablePartial) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5", partial = dir / "out.h5.partial";
  const Outcome o = run(hmco_run(out.string(), {}, "1000"), dir, "full", {"HMCO_TEST_FAIL_WRITE_AFTER=45"});
  EXPECT_EQ(o.code, 1);
  EXPECT_THAT(o.err, HasSubstr("writing " + partial.string() + " failed"));
  EXPECT_THAT(o.err, HasSubstr("No space left on device"));
  EXPECT_THAT(o.err, HasSubstr("--resume"));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(done_runs(partial), 40);  // checkpoints of 10 runs: the 5th would pass 45
  const Outcome resumed = run(hmco_run(out.string(), {"--resume"}), dir, "resume");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("40 of 120 runs already done"));
  EXPECT_EQ(compare_results(reference(dir), out), "");
}

// A real ENOSPC: the output on a tmpfs too small for the study, grown again before --resume.
TEST(IoFaults, RealFullFileSystemKeepsAResumablePartial) {
  const fs::path dir = scratch_dir(), mnt = dir / "mnt";
  fs::create_directories(mnt);
  if (geteuid() != 0 || mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=96k") != 0)
    GTEST_SKIP() << "needs root and mount(2) to make a small tmpfs";
  struct Unmount {
    fs::path p;
    ~Unmount() { umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  const fs::path out = mnt / "out.h5", partial = mnt / "out.h5.partial";
  const Outcome o = run(hmco_run(out.string()), dir, "full");
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("No space left on device"));
  EXPECT_THAT(o.err, HasSubstr("--resume"));
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(partial));
  ASSERT_EQ(mount("tmpfs", mnt.c_str(), "tmpfs", MS_REMOUNT, "size=16m"), 0);
  const Outcome resumed = run(hmco_run(out.string(), {"--resume"}), dir, "resume");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(compare_results(reference(dir), out), "");
}

TEST(NumericalFaults, DivergingStudyFinishesWithDivergedRunsAndFinitePrefixes) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const Outcome o = run(hmco_run(out.string(), {"--set", "learning.alpha0=1e6", "--set", "learning.alpha_schedule=constant",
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

// read_results on a real hmco output, damaged: every case is a FormatError naming the file.
std::string format_error(const fs::path& path) {
  try {
    results::read_results(path.string());
  } catch (const results::FormatError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "(no exception)";
}

TEST(HostileFiles, TruncatedAndMutilatedRealFiles) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const Outcome o = run(hmco_run(out.string(), {"--set", "study.replicates=8"}), dir, "run");
  ASSERT_EQ(o.code, 0) << o.err;
  const auto size = fs::file_size(out);
  int tried = 0;
  for (const double share : {0.0, 0.001, 0.01, 0.1, 0.5, 0.9, 0.99}) {
    const fs::path cut = dir / ("cut_" + std::to_string(tried++) + ".h5");
    fs::copy_file(out, cut);
    fs::resize_file(cut, static_cast<std::uintmax_t>(share * static_cast<double>(size)));
    const std::string e = format_error(cut);
    EXPECT_THAT(e, HasSubstr(cut.string())) << "truncated to " << share << ": " << e;
    EXPECT_THAT(e, ::testing::Not(HasSubstr("wrong exception type"))) << e;
    EXPECT_NE(e, "(no exception)") << "truncated to " << share;
  }
  for (const char* variable : {"grad", "status", "_nc4_non_coord_cell", "param_name", "run"}) {
    const fs::path mutilated = dir / (std::string("no_") + variable + ".h5");
    fs::copy_file(out, mutilated);
    const hid_t f = H5Fopen(mutilated.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, variable, H5P_DEFAULT), 0);
    ASSERT_GE(H5Fclose(f), 0);
    const std::string e = format_error(mutilated);
    EXPECT_THAT(e, HasSubstr(mutilated.string() + ": ")) << e;
    EXPECT_THAT(e, HasSubstr("missing")) << e;
  }
  // A file of another program: HDF5 with an unrelated dataset.
  const fs::path foreign = dir / "foreign.h5";
  const hid_t f = H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = 4;
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  H5Dclose(H5Dcreate2(f, "temperature", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Sclose(space);
  H5Fclose(f);
  EXPECT_THAT(format_error(foreign), HasSubstr("not an hmco result file"));
}

// Bad study configs given to `hmco run`: exit 2, a message naming the problem, no file created.
TEST(HostileConfigs, RejectedBeforeAnyWork) {
  const fs::path dir = scratch_dir();
  const std::string good = read_text(study_file());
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
      {replace("horizon = 50", "horizon = 0"), "scenario.horizon"},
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
    const fs::path out = dir / "out.h5";
    const Outcome o = run({HMCO_EXE, "run", study.string(), "-o", out.string(), "-q"}, dir, "bad");
    EXPECT_EQ(o.code, 2) << study << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr("hmco run: ")) << study;
    if (!needle.empty()) {
      EXPECT_THAT(o.err, HasSubstr(needle)) << study << ": " << o.err;
    }
    EXPECT_FALSE(fs::exists(out.string() + ".partial")) << study;
  }
  const Outcome bad_set = run(hmco_run((dir / "o.h5").string(), {"--set", "learning.gamma=2"}), dir, "bad_set");
  EXPECT_EQ(bad_set.code, 2);
  EXPECT_THAT(bad_set.err, HasSubstr("learning.gamma"));
}

}  // namespace
}  // namespace hmco::reliability
