// No command writes, replaces or deletes a file that belongs to something else
// (analysis/results/output_claim.hpp): not one of its inputs, under any spelling of its path;
// not another output's working file (OUT.partial, OUT.building, OUT.lock), live or not; not a
// file it did not create. --overwrite never extends to these; every refusal is exit 2 naming the
// path. A message that says finished runs are safe has read them back. Also: empty paths, working
// files that are not regular files, and a reader that closes the pipe (`| head -c1`).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <functional>

#include "tests/reliability/mid_study.hpp"
#include "tests/test_paths.hpp"

namespace hmco::reliability {
namespace {

using ::testing::AnyOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kPrecious = "precious: not an output of hmco\n";

std::vector<std::string> hmco(std::vector<std::string> args) {
  args.insert(args.begin(), hmco::test::hmco_exe());
  return args;
}

// A copy of the small study in `dir` (so tests may give it other names and links).
fs::path study_copy(const fs::path& dir, const std::string& name = "s.toml") {
  fs::copy_file(small_study().toml, dir / name, fs::copy_options::overwrite_existing);
  return dir / name;
}

fs::path seesaw_study() { return fs::path(hmco::test::source_dir()) / "studies" / "thesis" / "seesaw_human.toml"; }

// `argv` exits 2 with a message containing `message`, and changes nothing in `dir`.
void expect_refused(const std::vector<std::string>& argv, const fs::path& dir, const std::string& message) {
  const std::vector<std::string> before = files_in(dir);
  const Outcome o = run(argv, dir.parent_path(), "refused");
  EXPECT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 2) << argv[1] << " " << argv.back() << ": " << o.err;
  EXPECT_THAT(o.err, HasSubstr(message)) << argv[1];
  EXPECT_EQ(files_in(dir), before) << argv[1] << ": files created or removed";
}

// ---- (a) an input is never an output, by identity ----

TEST(OutputOwnership, TheStudyFileIsNeverAnOutputUnderAnySpelling) {
  const fs::path root = scratch_dir(), dir = root / "w";
  fs::create_directories(dir / "sub");
  const fs::path study = study_copy(dir);
  const std::string text = read_text(study);
  fs::create_symlink("s.toml", dir / "link.toml");
  fs::create_hard_link(study, dir / "hard.toml");
  fs::create_directory_symlink(dir, dir / "again");
  const std::vector<std::string> spellings = {study.string(), (dir / "." / "s.toml").string(),
                                              (dir / "sub" / ".." / "s.toml").string(), (dir / "link.toml").string(),
                                              (dir / "hard.toml").string(), (dir / "again" / "s.toml").string()};
  for (const std::string& target : spellings) {
    expect_refused(hmco({"run", study.string(), "-q", "--overwrite", "-o", target}), dir, "is the study file itself");
    expect_refused(hmco({"simulate", study.string(), "--overwrite", "-o", target}), dir, "is the study file itself");
    // The study given by another of its names.
    expect_refused(hmco({"run", (dir / "link.toml").string(), "-q", "--overwrite", "-o", target}), dir,
                   "is the study file itself");
  }
  EXPECT_EQ(read_text(study), text);
  EXPECT_TRUE(fs::is_symlink(dir / "link.toml"));
}

// A working file of the output (OUT.lock would be truncated, OUT.partial replaced) that is the
// study file: refused before the lock is taken.
TEST(OutputOwnership, NoWorkingFileOfTheOutputIsTheStudyFile) {
  const fs::path root = scratch_dir(), dir = root / "w";
  fs::create_directories(dir);
  for (const char* suffix : {".lock", ".partial", ".building"}) {
    const fs::path study = study_copy(dir, std::string("o.h5") + suffix);
    const std::string text = read_text(study);
    expect_refused(hmco({"run", study.string(), "-q", "--overwrite", "-o", (dir / "o.h5").string()}), dir,
                   "its working file " + study.string() + " is the study file itself");
    EXPECT_EQ(read_text(study), text) << suffix;
    fs::remove(study);
  }
}

TEST(OutputOwnership, AnInputOfMergeOrSummarizeIsNeverTheirOutput) {
  const fs::path root = scratch_dir(), dir = root / "w";
  fs::create_directories(dir);
  const fs::path in = dir / "in.h5";
  fs::copy_file(reference_result(), in);
  fs::create_symlink("in.h5", dir / "in_link.h5");
  fs::create_hard_link(in, dir / "in_hard.h5");
  const std::string bytes = read_text(in);
  for (const fs::path& target : {in, dir / "." / "in.h5", dir / "in_link.h5", dir / "in_hard.h5"}) {
    expect_refused(hmco({"merge", "--overwrite", "-o", target.string(), in.string()}), dir, "is an input of this command");
    expect_refused(hmco({"summarize", in.string(), "--overwrite", "--csv", target.string()}), dir,
                   "is an input of this command");
  }
  // The result file of an input journal is not written by a reader of that journal.
  fs::copy_file(complete_journal(), dir / "j.h5.partial");
  expect_refused(hmco({"summarize", (dir / "j.h5.partial").string(), "--csv", (dir / "j.h5").string()}), dir,
                 "its working file " + (dir / "j.h5.partial").string() + " is an input of this command");
  EXPECT_EQ(read_text(in), bytes);
}

// ---- (b) another output's working file is never an output ----

// Every writing command, onto `target` with --overwrite.
std::vector<std::vector<std::string>> writers_onto(const std::string& target, const fs::path& study) {
  return {hmco({"run", study.string(), "-q", "--overwrite", "-o", target}),
          hmco({"merge", "--overwrite", "-o", target, reference_result().string()}),
          hmco({"summarize", reference_result().string(), "--overwrite", "--csv", target}),
          hmco({"simulate", seesaw_study().string(), "--overwrite", "-o", target})};
}

TEST(OutputOwnership, AWorkingFileNameIsNeverAnOutputEvenWithOverwrite) {
  const fs::path root = scratch_dir(), dir = root / "w";
  fs::create_directories(dir);
  const fs::path study = study_copy(root);
  reference_result();
  for (const char* suffix : {".partial", ".building", ".lock"}) {
    const fs::path working = dir / (std::string("x.h5") + suffix);
    for (const bool exists : {false, true}) {
      if (exists) std::ofstream(working) << kPrecious;
      for (const auto& argv : writers_onto(working.string(), study))
        expect_refused(argv, dir, "has the name of");
      // Through a symlink whose target has a working file's name.
      fs::create_symlink(working.filename(), dir / "innocent.h5");
      for (const auto& argv : writers_onto((dir / "innocent.h5").string(), study))
        expect_refused(argv, dir, "(a symlink to ");
      fs::remove(dir / "innocent.h5");
      if (exists) {
        EXPECT_EQ(read_text(working), kPrecious) << suffix;
      }
    }
    fs::remove(working);
  }
}

// While `hmco run -o out.h5` runs, every writing command onto its live journal, lock, unfinished
// file or result (each with --overwrite) is refused naming the running process, and the run then
// finishes intact, leaving only its result.
TEST(OutputOwnership, TheLiveFilesOfARunningStudyAreUntouchable) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  reference_result();
  for (const Pace& pace : steady_paces()) {
    remove_output(out);
    Child first(hmco_run(pace, out), dir, "first");
    if (!wait_for_journal_runs(journal, 1, first)) {
      ASSERT_EQ(first.wait().code, 0);
      continue;
    }
    std::vector<Outcome> refusals;
    for (const char* suffix : {".partial", ".lock", ".building", ""})
      for (const auto& argv : writers_onto(out.string() + suffix, pace.study.toml))
        refusals.push_back(run(argv, dir, "second"));
    const bool overlapped = first.running();
    const Outcome o = first.wait();
    ASSERT_TRUE(exited_cleanly(o));
    ASSERT_EQ(o.code, 0) << o.err;
    if (!overlapped) continue;  // it ended before every contender was refused: slower pace
    for (const Outcome& r : refusals) {
      EXPECT_TRUE(exited_cleanly(r));
      EXPECT_EQ(r.code, 2) << r.err;
      EXPECT_THAT(r.err, HasSubstr("in use by process " + std::to_string(first.pid()))) << r.err;
    }
    expect_identical(out, dir, pace.study);
    EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
    return;
  }
  GTEST_SKIP() << "every pace of the study ended before the contenders were done";
}

// ---- (c) only what this process created is deleted or published ----

// A file put at OUT.building by someone else while the study runs makes writing the result fail,
// but it is neither deleted nor published; the runs are safe (read back) and --resume finishes.
TEST(OutputOwnership, AFailedPublishDeletesNoFileItDidNotCreate) {
  const fs::path dir = scratch_dir(), out = output_in(dir), building = out.string() + ".building";
  const auto attempt = interrupt_mid_study(dir, out, [&](Child&) { std::ofstream(building) << kPrecious; });
  ASSERT_TRUE(attempt.has_value()) << "every pace ended before the file could be put there";
  EXPECT_EQ(attempt->outcome.code, 1) << attempt->outcome.err;
  EXPECT_THAT(attempt->outcome.err, HasSubstr("all " + std::to_string(attempt->pace.study.runs) + " runs are safe in"));
  EXPECT_EQ(read_text(building), kPrecious);
  EXPECT_FALSE(fs::exists(out));
  fs::remove(building);
  const Outcome resumed = run(hmco_run(attempt->pace, out, {"--resume"}), dir, "resumed");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  expect_identical(out, dir, attempt->pace.study);
}

// The lock file removed under a running study (so a second command could now take the output): the
// study does not publish, says its runs are safe (they are: read back), and --resume finishes.
TEST(OutputOwnership, ARunWhoseLockWasRemovedDoesNotPublish) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  const std::string lock = out.string() + ".lock";
  const auto attempt = interrupt_mid_study(dir, out, [&](Child&) { fs::remove(lock); });
  ASSERT_TRUE(attempt.has_value()) << "every pace ended before the lock could be removed";
  EXPECT_EQ(attempt->outcome.code, 1) << attempt->outcome.err;
  EXPECT_THAT(attempt->outcome.err, HasSubstr(lock + " was removed or replaced while this command held it"));
  EXPECT_THAT(attempt->outcome.err, HasSubstr("all " + std::to_string(attempt->pace.study.runs) + " runs are safe in"));
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5.partial"));
  const Outcome resumed = run(hmco_run(attempt->pace, out, {"--resume"}), dir, "resumed");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  expect_identical(out, dir, attempt->pace.study);
}

// The journal replaced or removed under a running study: it never says the runs are safe, and
// it deletes neither the file now at the journal's name nor publishes a result.
struct JournalSwap {
  const char* name;
  bool interrupt;   // SIGINT right after the swap, else the study runs to its end
  bool impostor;    // a file is put at the journal's name (else the name stays empty)
};
const JournalSwap kSwaps[] = {{"ReplacedThenFinished", false, true},
                              {"RemovedThenFinished", false, false},
                              {"ReplacedThenInterrupted", true, true}};
void PrintTo(const JournalSwap& s, std::ostream* os) { *os << s.name; }

class JournalSwapped : public ::testing::TestWithParam<JournalSwap> {};

TEST_P(JournalSwapped, NoMessageSaysTheRunsAreSafe) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  const JournalSwap swap = GetParam();
  const auto attempt = interrupt_mid_study(dir, out, [&](Child& c) {
    fs::rename(journal, dir / "moved.partial");
    if (swap.impostor) std::ofstream(journal) << kPrecious;
    if (swap.interrupt) c.signal(SIGINT);
  });
  ASSERT_TRUE(attempt.has_value()) << "every pace ended before the journal could be swapped";
  const Outcome& o = attempt->outcome;
  ASSERT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_THAT(o.err, HasSubstr("the finished runs are not safe: " + journal.string() +
                               " is no longer the journal this run wrote"));
  EXPECT_THAT(o.err, Not(AnyOf(HasSubstr("are safe in"), HasSubstr("saved in"), HasSubstr("resume with"))));
  EXPECT_FALSE(fs::exists(out));
  if (swap.impostor) EXPECT_EQ(read_text(journal), kPrecious);
  else EXPECT_FALSE(fs::exists(journal));
  EXPECT_THAT(files_in(out.parent_path()), Not(::testing::Contains("out.h5.lock")));
}

INSTANTIATE_TEST_SUITE_P(Swaps, JournalSwapped, ::testing::ValuesIn(kSwaps),
                         [](const auto& info) { return std::string(info.param.name); });

// ---- what is at a working file's name ----

TEST(OutputOwnership, ALockFileThatIsSomethingElseIsNeitherWrittenNorRemoved) {
  const fs::path root = scratch_dir(), dir = root / "w";
  fs::create_directories(dir);
  const fs::path study = study_copy(root), out = dir / "o.h5", lock = dir / "o.h5.lock";
  // A hard link to another file, and a file with other content, under the lock's name.
  std::ofstream(dir / "data") << kPrecious;
  fs::create_hard_link(dir / "data", lock);
  expect_refused(hmco({"run", study.string(), "-q", "-o", out.string()}), dir, "names (hard links)");
  fs::remove(lock);
  std::ofstream(lock) << kPrecious;
  expect_refused(hmco({"run", study.string(), "-q", "-o", out.string()}), dir,
                 "holds something other than the description of a lock holder");
  expect_refused(hmco({"merge", "-o", out.string(), reference_result().string()}), dir, "is not a lock file hmco made");
  EXPECT_EQ(read_text(lock), kPrecious);
  EXPECT_EQ(read_text(dir / "data"), kPrecious);
  // Not a regular file at all: refused without opening it (a FIFO would not block, but refuses).
  fs::remove(lock);
  ASSERT_EQ(mkfifo(lock.c_str(), 0644), 0);
  expect_refused(hmco({"run", study.string(), "-q", "-o", out.string()}), dir, "is not a lock file hmco made");
  // Asking who holds it (for a refusal naming the owner) does not wait on the FIFO either.
  expect_refused(hmco({"run", study.string(), "-q", "-o", out.string() + ".partial"}), dir, "has the name of");
  EXPECT_TRUE(fs::is_fifo(lock));
}

// A journal or unfinished file that is a directory or a FIFO: exit 2 naming it (never deleted,
// never read, never waited on), for every flag.
TEST(OutputOwnership, AWorkingFileThatIsNotARegularFileIsRefused) {
  const fs::path root = scratch_dir(), dir = root / "w";
  fs::create_directories(dir);
  const fs::path study = study_copy(root), out = dir / "o.h5";
  for (const char* suffix : {".partial", ".building"}) {
    const fs::path working = out.string() + suffix;
    for (const bool fifo : {false, true}) {
      if (fifo) ASSERT_EQ(mkfifo(working.c_str(), 0644), 0);
      else fs::create_directories(working / "inside");
      const std::string kind = fifo ? "is a FIFO" : "is a directory";
      for (const std::vector<std::string>& flags :
           {std::vector<std::string>{}, {"--overwrite"}, {"--resume"}}) {
        std::vector<std::string> argv = hmco({"run", study.string(), "-q", "-o", out.string()});
        argv.insert(argv.end(), flags.begin(), flags.end());
        expect_refused(argv, dir, "its working file " + working.string() + " exists and " + kind);
      }
      expect_refused(hmco({"merge", "--overwrite", "-o", out.string(), reference_result().string()}), dir,
                     working.string() + " exists and " + kind);
      EXPECT_TRUE(fifo ? fs::is_fifo(working) : fs::exists(working / "inside"));
      fs::remove_all(working);
    }
  }
}

// --overwrite discards the old journal of the output, not another file that has its name.
TEST(OutputOwnership, OverwriteDiscardsOnlyAJournal) {
  const fs::path root = scratch_dir(), dir = root / "w";
  fs::create_directories(dir);
  const fs::path study = study_copy(root), out = dir / "o.h5", journal = dir / "o.h5.partial";
  std::ofstream(journal) << kPrecious;
  expect_refused(hmco({"run", study.string(), "-q", "--overwrite", "-o", out.string()}), dir,
                 journal.string() + " exists and is not an hmco run journal");
  EXPECT_EQ(read_text(journal), kPrecious);
  fs::copy_file(complete_journal(), journal, fs::copy_options::overwrite_existing);  // a journal: discarded
  const Outcome o = run(hmco({"run", study.string(), "-q", "--overwrite", "-o", out.string()}), root, "overwrite");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(files_in(dir), ElementsAre("o.h5"));
}

TEST(OutputOwnership, EmptyPathsAreRefused) {
  const fs::path root = scratch_dir(), dir = root / "w";
  fs::create_directories(dir);
  const fs::path study = study_copy(dir);
  const std::string ref = reference_result().string();
  const auto in_dir = [&](std::vector<std::string> argv) {  // run in `dir`, where `small.h5` would appear
    const std::vector<std::string> before = files_in(dir);
    const Outcome o = run(hmco(std::move(argv)), dir, "empty");
    EXPECT_EQ(files_in(dir).size(), before.size() + 2) << "only the logs: " << o.err;  // empty.out, empty.err
    return o;
  };
  for (const auto& [argv, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"run", study.string(), "-q", "-o", ""}, "hmco run: -o \"\": the output path is empty"},
           {{"run", study.string(), "-q", "--shard", ""}, "hmco run: --shard \"\": expected I/N"},
           {{"merge", "-o", "", ref}, "hmco merge: -o \"\": the output path is empty"},
           {{"summarize", ref, "--csv", ""}, "hmco summarize: --csv \"\": the output path is empty"},
           {{"simulate", seesaw_study().string(), "-o", ""}, "hmco simulate: -o \"\": the output path is empty"}}) {
    const Outcome o = in_dir(argv);
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_THAT(o.err, HasSubstr(message));
    EXPECT_TRUE(o.out.empty()) << "nothing on stdout either: " << o.out.substr(0, 200);
    fs::remove(dir / "empty.out");
    fs::remove(dir / "empty.err");
  }
}

// ---- a reader that closes the pipe ----

// Runs argv with stdout and stderr on a pipe whose reader has gone (`| head -c1` after its byte),
// SIGPIPE at its default (a shell gives that); `during(pid)` is called once while it runs.
// Returns the exit code (128 + signal if killed by one).
int with_closed_pipe(const std::vector<std::string>& argv, const fs::path& cwd,
                     const std::function<void(pid_t)>& during = nullptr) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &pipe_signal);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  const pid_t pid = spawn_in(argv, cwd, {}, &actions, &attr);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return 127;
  }
  close(fds[0]);  // the only reader: from now on every write of the child meets a closed pipe
  close(fds[1]);
  if (during) during(pid);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(ClosedPipe, ARunFinishesAndLeavesOnlyItsFile) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  // Not quiet: the progress line and the closing message both meet the closed pipe.
  std::vector<std::string> argv = hmco_run(fast(), out);
  argv.erase(std::find(argv.begin(), argv.end(), "-q"));
  EXPECT_EQ(with_closed_pipe(argv, dir), 0);
  expect_identical(out, dir);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
}

TEST(ClosedPipe, AnInterruptedRunKeepsItsJournalAndRemovesItsLock) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_of(out);
  for (const Pace& pace : steady_paces()) {
    remove_output(out);
    bool caught = false;
    std::vector<std::string> argv = hmco_run(pace, out);
    argv.erase(std::find(argv.begin(), argv.end(), "-q"));
    const int code = with_closed_pipe(argv, dir, [&](pid_t pid) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds());
      while (std::chrono::steady_clock::now() < deadline && !fs::exists(out)) {
        if (journal_runs(journal) >= 10) {
          kill(pid, SIGINT);
          caught = true;
          return;
        }
        sleep_ms(5);
      }
    });
    if (!caught) {
      ASSERT_EQ(code, 0);
      continue;
    }
    if (code == 0) continue;  // it ended before the signal arrived
    EXPECT_EQ(code, 130);
    EXPECT_GE(journal_runs(journal), 10);
    EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5.partial"));
    const Outcome resumed = run(hmco_run(pace, out, {"--resume"}), dir, "resumed");
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    expect_identical(out, dir, pace.study);
    return;
  }
  GTEST_SKIP() << "every pace ended before it could be interrupted";
}

TEST(ClosedPipe, OutputOnStdoutEndsQuietly) {
  const fs::path dir = scratch_dir();
  const std::string ref = reference_result().string(), study = small_study().toml;
  for (const std::vector<std::string>& argv :
       {hmco({"summarize", ref}), hmco({"simulate", seesaw_study().string(), "--steps", "100000"}), hmco({"keys"}),
        hmco({"plan", study}), hmco({"summarize", ref, "--csv", (dir / "t.csv").string()})})
    EXPECT_EQ(with_closed_pipe(argv, dir), 0) << argv[1];
  EXPECT_TRUE(fs::exists(dir / "t.csv")) << "the CSV file is written although the table went nowhere";
  EXPECT_THAT(files_in(dir), ElementsAre("t.csv"));
}

}  // namespace
}  // namespace hmco::reliability
