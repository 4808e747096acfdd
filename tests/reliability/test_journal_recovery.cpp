// `hmco run --resume` on the journals a crash, a full disk or a user can leave: a torn or damaged
// tail is cut and exactly the runs after the cut are computed again (the result is the
// uninterrupted file); a journal that cannot be trusted (damaged header, another config, seed,
// version or shard) is refused with exit 2 and left as it was.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "tests/reliability/study_fixtures.hpp"

namespace hmco::reliability {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

constexpr std::int64_t kRuns = 120;  // small_study.toml

std::string runs_done_text(std::int64_t done) {
  return std::to_string(done) + " of " + std::to_string(kRuns) + " runs already done, computing the other " +
         std::to_string(kRuns - done);
}

void flip_byte(const fs::path& path, std::int64_t offset) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(offset);
  const char c = static_cast<char>(f.get() ^ 0x5a);
  f.seekp(offset);
  f.put(c);
}

// `dst`: the journal `src` with its header changed by `modify`, records copied unchanged.
void rewrite_journal(const fs::path& src, const fs::path& dst, const std::function<void(results::JournalHeader&)>& modify) {
  const results::JournalScan scan = results::scan_journal(src.string());
  results::JournalHeader header = scan.header;
  modify(header);
  fs::remove(dst);
  results::JournalWriter writer = results::JournalWriter::create(dst.string(), header);
  for (std::int64_t at : record_offsets(scan)) writer.append(results::read_journal_record(src.string(), scan, at));
  writer.close();
}

Outcome resume(const fs::path& out, const fs::path& dir, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"--resume"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run(hmco_run(fast(), out, args), dir, "resume");
}

// --resume refused with exit 2 and every one of `messages`; the journal is left byte for byte as it was.
void expect_refused(const fs::path& out, const fs::path& dir, const std::vector<std::string>& extra,
                    const std::vector<std::string>& messages) {
  const fs::path journal = journal_of(out);
  const std::string before = read_text(journal);
  const Outcome o = resume(out, dir, extra);
  EXPECT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 2) << o.err;
  for (const std::string& m : messages) EXPECT_THAT(o.err, HasSubstr(m));
  EXPECT_EQ(read_text(journal), before) << "a refused resume changed the journal";
  EXPECT_FALSE(fs::exists(out));
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5.partial"));
}

// Resumes to the uninterrupted result, saying how many runs it found and that it cut a tail.
void expect_resumed(const fs::path& out, const fs::path& dir, std::int64_t intact, bool tail_cut) {
  const Outcome o = resume(out, dir);
  ASSERT_TRUE(exited_cleanly(o));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.err, HasSubstr(runs_done_text(intact)));
  if (tail_cut) {
    EXPECT_THAT(o.err, HasSubstr("are cut off and the runs they held computed again"));
  }
  expect_identical(out, dir);
  EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
}

// The journal of a whole run reads back to its last byte, every record intact (its runs record no
// episode returns: empty arrays, which the reader must decode without touching a null buffer).
TEST(Journal, CompleteJournalScansToItsEnd) {
  const std::string path = complete_journal().string();
  const results::JournalScan scan = results::scan_journal(path);
  EXPECT_EQ(scan.runs_done, kRuns);
  EXPECT_EQ(scan.tail_problem, "");
  EXPECT_EQ(scan.valid_bytes, scan.file_bytes);
  for (std::int64_t at : record_offsets(scan)) {
    const RunRecord r = results::read_journal_record(path, scan, at);
    EXPECT_EQ(results::record_problem(r, scan.header.shape), "") << "record at byte " << at;
  }
}

TEST(Resume, WithoutJournalIsRefused) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  const Outcome o = resume(out, dir);
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("--resume: no journal " + journal_of(out).string() + " to resume"));
  EXPECT_THAT(files_in(out.parent_path()), IsEmpty());
}

TEST(Resume, FreshRunRefusesToClobberAJournal) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_with_runs(out, 30);
  const std::string before = read_text(journal);
  const Outcome o = run(hmco_run(fast(), out), dir, "fresh");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.err, HasSubstr("pass --resume to continue it, or --overwrite to discard it and start over"));
  EXPECT_EQ(read_text(journal), before);
  EXPECT_EQ(journal_runs(journal), 30);
}

TEST(Resume, CompleteJournalOnlyNeedsTheResultFile) {
  // Every run appended, killed before the result file was published.
  const fs::path dir = scratch_dir(), out = output_in(dir);
  journal_with_runs(out, kRuns);
  expect_resumed(out, dir, kRuns, false);
}

TEST(Resume, LeftoverBuildingFileOfAKilledRunIsReplaced) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  journal_with_runs(out, 30);
  std::ofstream(out.string() + ".building") << "half-written result file";
  expect_resumed(out, dir, 30, false);
}

// ---- a torn or damaged tail: cut, and exactly the runs after the cut computed again ----

struct Cut {
  const char* name;
  std::int64_t (*offset)(std::int64_t last_record, std::int64_t file_bytes);  // where to truncate
};

const Cut kCuts[] = {
    {"OneByteIntoTheLastRecord", [](std::int64_t last, std::int64_t) { return last + 1; }},
    {"InsideTheFrame", [](std::int64_t last, std::int64_t) { return last + 12; }},
    {"FrameWithoutPayload", [](std::int64_t last, std::int64_t) { return last + 24; }},
    {"HalfThePayload", [](std::int64_t last, std::int64_t end) { return last + 24 + (end - last - 24) / 2; }},
    {"LastByteMissing", [](std::int64_t, std::int64_t end) { return end - 1; }},
};

void PrintTo(const Cut& c, std::ostream* os) { *os << c.name; }

class TornTail : public ::testing::TestWithParam<Cut> {};

TEST_P(TornTail, IsCutAndItsRunComputedAgain) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_with_runs(out, kRuns);
  const results::JournalScan scan = results::scan_journal(journal.string());
  const std::int64_t cut = GetParam().offset(record_offsets(scan).back(), scan.file_bytes);
  fs::resize_file(journal, static_cast<std::uintmax_t>(cut));
  const results::JournalScan torn = results::scan_journal(journal.string());
  EXPECT_EQ(torn.runs_done, kRuns - 1);
  EXPECT_THAT(torn.tail_problem, HasSubstr("the file ends inside a record"));
  expect_resumed(out, dir, kRuns - 1, true);
}

INSTANTIATE_TEST_SUITE_P(Cuts, TornTail, ::testing::ValuesIn(kCuts),
                         [](const auto& info) { return std::string(info.param.name); });

struct Flip {
  const char* name;
  std::size_t record;   // index, in file order, of the damaged record
  std::int64_t offset;  // of the flipped byte within it (the frame is 24 bytes)
};

const Flip kFlips[] = {
    {"PayloadOfAMiddleRecord", 60, 100},
    {"MarkerOfAMiddleRecord", 60, 0},
    {"LengthOfTheFirstRecord", 0, 9},
    {"ChecksumOfTheLastRecord", kRuns - 1, 17},
};

void PrintTo(const Flip& f, std::ostream* os) { *os << f.name; }

class FlippedByte : public ::testing::TestWithParam<Flip> {};

TEST_P(FlippedByte, EndsTheIntactPrefixAndEveryRunFromThereIsComputedAgain) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_with_runs(out, kRuns);
  const std::vector<std::int64_t> offsets = record_offsets(results::scan_journal(journal.string()));
  flip_byte(journal, offsets[GetParam().record] + GetParam().offset);
  const std::int64_t intact = static_cast<std::int64_t>(GetParam().record);
  const results::JournalScan scan = results::scan_journal(journal.string());
  EXPECT_EQ(scan.runs_done, intact);
  EXPECT_NE(scan.tail_problem, "");
  expect_resumed(out, dir, intact, true);
}

INSTANTIATE_TEST_SUITE_P(Flips, FlippedByte, ::testing::ValuesIn(kFlips),
                         [](const auto& info) { return std::string(info.param.name); });

// ---- journals that cannot be trusted: refused, kept ----

struct Damage {
  const char* name;
  std::function<void(const fs::path& journal)> apply;
  const char* message;
};

const Damage kDamages[] = {
    {"TextFile", [](const fs::path& j) { std::ofstream(j, std::ios::trunc) << "not a journal\n"; },
     "not an hmco run journal"},
    {"CutInsideTheMagic", [](const fs::path& j) { fs::resize_file(j, 6); }, "not an hmco run journal"},
    {"CutInsideTheHeader", [](const fs::path& j) { fs::resize_file(j, 100); }, "run journal header damaged"},
    {"ByteFlippedInTheHeader", [](const fs::path& j) { flip_byte(j, 40); }, "header damaged (checksum mismatch)"},
    {"HeaderLengthDamaged", [](const fs::path& j) { flip_byte(j, 14); }, "run journal header damaged"},
    {"FutureFormatVersion", [](const fs::path& j) { flip_byte(j, 8); }, "run journal format"},
    {"EmptyFile", [](const fs::path& j) { fs::resize_file(j, 0); }, "not an hmco run journal"},
};

void PrintTo(const Damage& d, std::ostream* os) { *os << d.name; }

class DamagedHeader : public ::testing::TestWithParam<Damage> {};

TEST_P(DamagedHeader, IsRefusedAndTheJournalKept) {
  const fs::path dir = scratch_dir(), out = output_in(dir), journal = journal_with_runs(out, 30);
  GetParam().apply(journal);
  expect_refused(out, dir, {}, {"cannot resume from " + journal.string(), GetParam().message});
}

INSTANTIATE_TEST_SUITE_P(Damages, DamagedHeader, ::testing::ValuesIn(kDamages),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Resume, OtherConfigOrSeedIsRefusedAndTheJournalKept) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  journal_with_runs(out, 30);
  expect_refused(out, dir, {"--set", "learning.gamma=0.9"}, {"was started with another study config", "gamma"});
  expect_refused(out, dir, {"--seed", "99"}, {"another study config", "seed"});
  expect_resumed(out, dir, 30, false);  // and the right command still resumes it
}

TEST(Resume, OtherHmcoVersionIsRefused) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  rewrite_journal(journal_with_runs(dir / "src.h5", 30), journal_of(out),
                  [](results::JournalHeader& h) { h.hmco_version = "0.0.1-old"; });
  expect_refused(out, dir, {}, {"it was written by hmco 0.0.1-old"});
}

TEST(Resume, OtherStudyShapeIsRefused) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  rewrite_journal(journal_with_runs(dir / "src.h5", 30), journal_of(out),
                  [](results::JournalHeader& h) { h.shape.episodes += 1; });
  expect_refused(out, dir, {}, {"study shape differs"});
}

TEST(Resume, JournalOfAnotherShardNamesTheShardToUse) {
  const fs::path dir = scratch_dir(), out = output_in(dir);
  // A shard journal with 10 runs: the 11th append fails.
  const Outcome o = run(hmco_run(fast(), out, {"--shard", "0/2"}), dir, "shard", {"HMCO_TEST_FAULT=journal_append:11"});
  ASSERT_EQ(o.code, 1) << o.err;
  ASSERT_EQ(journal_runs(journal_of(out)), 10);
  expect_refused(out, dir, {}, {"it is shard 0/2; resume it with --shard 0/2"});
  expect_refused(out, dir, {"--shard", "1/2"}, {"it is shard 0/2; resume it with --shard 0/2 instead of --shard 1/2"});
  expect_refused(out, dir, {"--shard", "0/3"}, {"resume it with --shard 0/2 instead of --shard 0/3"});
  // And a whole-study journal resumed as a shard.
  const fs::path whole = output_in(dir / "whole");
  journal_with_runs(whole, 30);
  expect_refused(whole, dir, {"--shard", "0/2"},
                 {"it holds the whole study, not a shard; resume it without --shard instead of --shard 0/2"});
}

}  // namespace
}  // namespace hmco::reliability
