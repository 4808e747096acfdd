// Interrupt (SIGINT, SIGTERM, a second SIGINT, SIGKILL) a running `hmco run`, resume it, and check
// the result is bit-identical, variable for variable, to an uninterrupted run; plus every way a
// resume is refused or repairs a damaged partial file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include "tests/reliability/child_process.hpp"

namespace hmco::reliability {
namespace {

using ::testing::HasSubstr;

constexpr std::int64_t kRuns = 120;  // tests/reliability/data/small_study.toml

fs::path reference(const fs::path&) { return reference_result(); }

void expect_identical(const fs::path& ref, const fs::path& out, const fs::path& dir) {
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(compare_results(ref, out), "");
  EXPECT_EQ(h5diff_datasets(ref, out, dir), "");
}

// Starts the study, waits until the .partial file holds some finished runs, sends `signal`.
Outcome interrupt(const fs::path& dir, const fs::path& out, int signal, bool twice = false) {
  const Child c = spawn(hmco_run(out.string()), dir, "interrupted");
  const bool some_done = wait_for_done_runs(out.string() + ".partial", 20);
  EXPECT_TRUE(some_done) << "no finished runs appeared in the .partial file";
  kill(c.pid, signal);
  if (twice) kill(c.pid, signal);
  Outcome o;
  o.code = wait_for(c);
  o.err = read_text(c.stderr_path);
  return o;
}

// The command the interrupted run printed after "resume with:".
std::string printed_resume_command(const std::string& err) {
  const std::size_t at = err.find("resume with:\n");
  if (at == std::string::npos) return {};
  std::string cmd = err.substr(at + 13);
  cmd = cmd.substr(cmd.find_first_not_of(' '));
  return cmd.substr(0, cmd.find('\n'));
}

class SignalResume : public ::testing::TestWithParam<int> {};

TEST_P(SignalResume, StopsCleanlyAndResumesToTheUninterruptedResult) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5", partial = dir / "out.h5.partial";
  const fs::path ref = reference(dir);
  const Outcome o = interrupt(dir, out, GetParam());
  EXPECT_EQ(o.code, 130) << o.err;
  EXPECT_THAT(o.err, HasSubstr("interrupted after"));
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(partial));
  const std::int64_t saved = done_runs(partial);
  EXPECT_GE(saved, 20);
  EXPECT_LT(saved, kRuns) << "the interrupt came too late to test anything";
  // The printed command, run as printed, finishes the study.
  const std::string cmd = printed_resume_command(o.err);
  ASSERT_THAT(cmd, HasSubstr("--resume"));
  EXPECT_THAT(cmd, HasSubstr("-o " + out.string()));
  const Outcome resumed = run({"/bin/sh", "-c", cmd}, dir, "resumed");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr(std::to_string(saved) + " of 120 runs already done"));
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_FALSE(fs::exists(partial.string() + ".prev"));
  expect_identical(ref, out, dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, SignalResume, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return info.param == SIGINT ? "SIGINT" : "SIGTERM"; });

TEST(Interrupt, SecondSigintExitsAtOnceLeavingAResumablePartial) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const Outcome o = interrupt(dir, out, SIGINT, /*twice=*/true);
  EXPECT_EQ(o.code, 130) << o.err;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(out.string() + ".partial"));
  const Outcome resumed = run(hmco_run(out.string(), {"--resume"}), dir, "resumed");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  expect_identical(reference(dir), out, dir);
}

TEST(Interrupt, SigkillThenResumeEqualsUninterrupted) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5", partial = dir / "out.h5.partial";
  const Outcome o = interrupt(dir, out, SIGKILL);
  EXPECT_EQ(o.code, 128 + SIGKILL);
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(partial));
  const std::int64_t saved = done_runs(partial);
  EXPECT_GE(saved, 20) << "a killed run keeps the runs of its last checkpoint";
  const Outcome resumed = run(hmco_run(out.string(), {"--resume"}), dir, "resumed");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  expect_identical(reference(dir), out, dir);
}

TEST(Interrupt, SigkillDuringResumeThenResumeAgain) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  // A partial file with 30 runs, made quickly by the injected write failure.
  const Outcome failed = run(hmco_run(out.string(), {}, "1000"), dir, "first", {"HMCO_TEST_FAIL_WRITE_AFTER=30"});
  ASSERT_EQ(failed.code, 1) << failed.err;
  const Child c = spawn(hmco_run(out.string(), {"--resume"}), dir, "resume1");
  ASSERT_TRUE(wait_for_done_runs(out.string() + ".partial", 50));
  kill(c.pid, SIGKILL);
  EXPECT_EQ(wait_for(c), 128 + SIGKILL);
  const Outcome resumed = run(hmco_run(out.string(), {"--resume"}), dir, "resume2");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  expect_identical(reference(dir), out, dir);
}

// A partial file with 30 finished runs, from an injected write failure (fast and deterministic).
fs::path partial_with_30_runs(const fs::path& dir, const fs::path& out) {
  const Outcome o = run(hmco_run(out.string(), {}, "1000"), dir, "failed", {"HMCO_TEST_FAIL_WRITE_AFTER=30"});
  EXPECT_EQ(o.code, 1) << o.err;
  const fs::path partial = out.string() + ".partial";
  EXPECT_EQ(done_runs(partial), 30);
  return partial;
}

TEST(Resume, WithoutPartialFileIsRefused) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const Outcome o = run(hmco_run(out.string(), {"--resume"}), dir, "resume");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("no partial result file " + out.string() + ".partial to resume"));
  EXPECT_FALSE(fs::exists(out));
}

TEST(Resume, FreshRunRefusesToClobberAPartialFile) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const fs::path partial = partial_with_30_runs(dir, out);
  const Outcome o = run(hmco_run(out.string()), dir, "fresh");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("pass --resume to continue it or --overwrite to start over"));
  EXPECT_EQ(done_runs(partial), 30);
}

TEST(Resume, OtherConfigIsRefusedAndThePartialKept) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const fs::path partial = partial_with_30_runs(dir, out);
  const Outcome o = run(hmco_run(out.string(), {"--resume", "--set", "learning.gamma=0.9"}), dir, "resume");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("was started with another study config"));
  EXPECT_THAT(o.err, HasSubstr("gamma"));
  EXPECT_EQ(done_runs(partial), 30);
  const Outcome seed = run(hmco_run(out.string(), {"--resume", "--seed", "99"}), dir, "resume_seed");
  EXPECT_EQ(seed.code, 2);
  EXPECT_THAT(seed.err, HasSubstr("seed"));
}

TEST(Resume, OtherHmcoVersionIsRefused) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const fs::path partial = partial_with_30_runs(dir, out);
  const hid_t f = H5Fopen(partial.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Adelete(f, "hmco_version"), 0);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, "hmco_version", type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* old = "0.0.1-old";
  ASSERT_GE(H5Awrite(a, type, &old), 0);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  ASSERT_GE(H5Fclose(f), 0);
  const Outcome o = run(hmco_run(out.string(), {"--resume"}), dir, "resume");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("was written by hmco 0.0.1-old"));
}

TEST(Resume, ForeignOrTruncatedPartialIsRefused) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5", partial = dir / "out.h5.partial";
  std::ofstream(partial) << "not an HDF5 file\n";
  Outcome o = run(hmco_run(out.string(), {"--resume"}), dir, "text");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("cannot resume from " + partial.string()));
  EXPECT_THAT(o.err, HasSubstr("not an HDF5 file"));
  partial_with_30_runs(dir, dir / "other.h5");
  fs::copy_file(dir / "other.h5.partial", partial, fs::copy_options::overwrite_existing);
  fs::resize_file(partial, 600);
  o = run(hmco_run(out.string(), {"--resume"}), dir, "truncated");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_THAT(o.err, HasSubstr("cannot resume from"));
}

TEST(Resume, TornChunkIsRecomputed) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const fs::path partial = partial_with_30_runs(dir, out);
  // Overwrite the first `theta` chunk (runs 0..) with garbage, as a crash mid-write could.
  const hid_t f = H5Fopen(partial.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t ds = H5Dopen2(f, "theta", H5P_DEFAULT);
  const hsize_t origin[3] = {0, 0, 0};
  haddr_t address = 0;
  hsize_t size = 0;
  unsigned mask = 0;
  ASSERT_GE(H5Dget_chunk_info_by_coord(ds, origin, &mask, &address, &size), 0);
  H5Dclose(ds);
  H5Fclose(f);
  ASSERT_GT(size, 16u);
  {
    std::fstream file(partial, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(address + size / 2));
    const std::string garbage(16, '\x5a');
    file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  const Outcome o = run(hmco_run(out.string(), {"--resume"}), dir, "resume");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("unreadable, recomputed"));
  expect_identical(reference(dir), out, dir);
}

TEST(Resume, LeftoverPrevFileFromADeadResumeIsPreferred) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const fs::path partial = partial_with_30_runs(dir, out);
  // A resume that died while copying: the old file moved to .prev, a half-built .partial.
  fs::rename(partial, partial.string() + ".prev");
  std::ofstream(partial) << "half-built";
  const Outcome o = run(hmco_run(out.string(), {"--resume"}), dir, "resume");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr("30 of 120 runs already done"));
  EXPECT_FALSE(fs::exists(partial.string() + ".prev"));
  expect_identical(reference(dir), out, dir);
}

TEST(Resume, CompletePartialOnlyNeedsTheRename) {
  const fs::path dir = scratch_dir(), out = dir / "out.h5";
  const fs::path ref = reference(dir);
  // Every run written, killed before the rename: a finished file under the partial name.
  fs::copy_file(ref, out.string() + ".partial");
  const Outcome resumed = run(hmco_run(out.string(), {"--resume"}), dir, "resume");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("120 of 120 runs already done"));
  expect_identical(ref, out, dir);
}

}  // namespace
}  // namespace hmco::reliability
