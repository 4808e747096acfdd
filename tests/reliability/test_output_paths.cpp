// Output paths `hmco run` cannot or must not use: refused with exit 2 before any work (nothing is
// created, not even the lock), and files a symlink points at are never written through it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/reliability/study_fixtures.hpp"

namespace hmco::reliability {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// `hmco run` with output `out` exits 2 with `message`; the directory `watched` is unchanged.
void expect_refused_before_any_work(const fs::path& out, const fs::path& dir, const fs::path& watched,
                                    const std::string& message, const std::vector<std::string>& extra = {}) {
  const std::vector<std::string> before = files_in(watched);
  const Outcome o = run(hmco_run(fast(), out, extra), dir, "refused");
  EXPECT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_THAT(o.err, HasSubstr("hmco run: "));
  EXPECT_THAT(o.err, HasSubstr(message));
  EXPECT_EQ(files_in(watched), before) << "files were created for " << out;
}

TEST(OutputPath, FileNameTooLongForTheBuildingFileIsRefused) {
  const fs::path dir = scratch_dir(), o = dir / "o";
  fs::create_directories(o);
  const std::string name = std::string(247, 'a') + ".h5";  // 250 bytes; + ".building" > NAME_MAX
  expect_refused_before_any_work(o / name, dir, o, "the file name has 250 bytes");
  EXPECT_THAT(files_in(o), IsEmpty());
}

TEST(OutputPath, DirectoryIsRefused) {
  const fs::path dir = scratch_dir(), o = dir / "o";
  fs::create_directories(o / "out.h5");
  expect_refused_before_any_work(o / "out.h5", dir, o, "is a directory");
  expect_refused_before_any_work(o / "out.h5", dir, o, "is a directory", {"--overwrite"});
  EXPECT_THAT(files_in(o / "out.h5"), IsEmpty());
  expect_refused_before_any_work(o.string() + "/", dir, o, "names a directory");
}

TEST(OutputPath, SymlinkLoopIsRefused) {
  const fs::path dir = scratch_dir(), o = dir / "o";
  fs::create_directories(o);
  fs::create_symlink("loop_b", o / "loop_a");
  fs::create_symlink("loop_a", o / "loop_b");
  expect_refused_before_any_work(o / "loop_a", dir, o, "Too many levels of symbolic links");
  expect_refused_before_any_work(o / "loop_a" / "out.h5", dir, o, "Too many levels of symbolic links");
}

TEST(OutputPath, UnderAFileOrInAMissingDirectoryIsRefused) {
  const fs::path dir = scratch_dir(), o = dir / "o";
  fs::create_directories(o);
  std::ofstream(o / "plain") << "x";
  expect_refused_before_any_work(o / "plain" / "out.h5", dir, o, "is not a directory");
  expect_refused_before_any_work(o / "no" / "such" / "dir" / "out.h5", dir, o,
                                 "the directory " + (o / "no" / "such" / "dir").string() + " does not exist");
  EXPECT_EQ(read_text(o / "plain"), "x");
}

TEST(OutputPath, ExistingOutputIsRefusedUnlessOverwrite) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  std::ofstream(out) << "precious";
  expect_refused_before_any_work(out, dir, out.parent_path(), out.string() + " exists; pass --overwrite to replace it");
  expect_refused_before_any_work(out, dir, out.parent_path(), out.string() + " exists", {"--resume"});
  EXPECT_EQ(read_text(out), "precious");
  const Outcome o = run(hmco_run(fast(), out, {"--overwrite"}), dir, "overwrite");
  ASSERT_EQ(o.code, 0) << o.err;
  expect_identical(out, dir);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
}

// --overwrite with OUT.h5 and OUT.h5.partial symlinks to other files: the links are replaced, the
// files they point at are not touched.
TEST(OutputPath, OverwriteNeverWritesThroughSymlinks) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  std::ofstream(dir / "precious_result") << "not yours";
  std::ofstream(dir / "precious_journal") << "not yours either";
  fs::create_symlink(dir / "precious_result", out);
  fs::create_symlink(dir / "precious_journal", journal);
  // Without --overwrite the journal link is refused as an existing journal; with --resume it is
  // refused as a link: appending through it would change the file it points at.
  fs::remove(out);
  expect_refused_before_any_work(out, dir, out.parent_path(), "pass --resume to continue it");
  const Outcome resumed = run(hmco_run(fast(), out, {"--resume"}), dir, "resume");
  EXPECT_EQ(resumed.code, 2) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr(journal.string() + " is a symbolic link"));
  fs::create_symlink(dir / "precious_result", out);
  const Outcome o = run(hmco_run(fast(), out, {"--overwrite"}), dir, "overwrite");
  ASSERT_TRUE(exited_cleanly(o));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(read_text(dir / "precious_result"), "not yours");
  EXPECT_EQ(read_text(dir / "precious_journal"), "not yours either");
  EXPECT_FALSE(fs::is_symlink(out));
  expect_identical(out, dir);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
}

}  // namespace
}  // namespace hmco::reliability
