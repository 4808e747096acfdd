// The study limits (engine/limits.hpp) as a property of every layer: at each limit, what validation
// accepts the writers write and the readers read back — the run journal and the result file — and
// one past it, validation refuses the study naming the key and the range, the writers refuse to
// write it and the readers refuse a file forged to hold it. Records are small (one trace row), so
// the extremes are cheap: only the shape is at the limit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "analysis/results/file_checksum.hpp"
#include "analysis/results/result_from_journal.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/result_writer.hpp"
#include "analysis/results/run_journal.hpp"
#include "analysis/results/schema.hpp"
#include "engine/limits.hpp"
#include "studies/config/study_loader.hpp"
#include "tests/analysis/sample_results.hpp"
#include "tests/analysis/scratch_dir.hpp"

namespace hmco::results {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using i64 = std::int64_t;

// ---- records and journals ----

// A finished run of one trace row (the initial policy) that fits `shape`.
RunRecord one_row_record(const RecordShape& shape, i64 run) {
  RunRecord r;
  r.spec.run = run;
  r.spec.cell = static_cast<std::int32_t>(run / shape.replicates);
  r.spec.replicate = static_cast<std::int32_t>(run % shape.replicates);
  r.status = Status::kMaxUpdates;
  r.rows = 1;
  r.n_episodes = 3;
  r.n_steps = 7;
  for (i64 p = 0; p < shape.params; ++p) r.theta.push_back(0.25 + static_cast<double>(p) + static_cast<double>(run));
  r.theta_final = r.theta;
  r.sigma.assign(static_cast<std::size_t>(shape.agents), 0.1);
  return r;
}

void expect_same(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.spec.run, b.spec.run);
  EXPECT_EQ(a.spec.cell, b.spec.cell);
  EXPECT_EQ(a.spec.replicate, b.spec.replicate);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.theta_final, b.theta_final);
  EXPECT_EQ(a.sigma, b.sigma);
  EXPECT_EQ(a.n_steps, b.n_steps);
}

// Every shape length at its limit at once.
RecordShape shape_at_the_limits() {
  RecordShape s;
  s.runs = limits::kMaxRuns;
  s.replicates = limits::kMaxReplicates;  // cells = 1e5
  s.updates = limits::kMaxTraceRows;
  s.params = limits::kMaxParams;
  s.agents = limits::kMaxAgents;
  s.episodes = limits::kMaxEpisodes;
  return s;
}

// `texts`: the config and the command line at their limit too (else short).
JournalHeader header_at_the_limits(bool texts = true) {
  const std::size_t text_bytes = texts ? static_cast<std::size_t>(limits::kMaxTextBytes) : 8;
  JournalHeader h;
  h.hmco_version = "0.0.test";
  h.git_commit = "abc";
  h.command_line = std::string(text_bytes, 'c');
  h.shard = "1/2";
  h.config_toml = std::string(text_bytes, 't');
  h.shape = shape_at_the_limits();
  h.first_run = limits::kMaxRuns - 5;
  h.end_run = limits::kMaxRuns;
  return h;
}

// The journal's header bytes exactly as run_journal.hpp lays them out (the reader's view of a
// forged file: any numbers, any string lengths).
void write_raw_journal(const fs::path& path, const JournalHeader& h, std::uint32_t format = kJournalFormatVersion) {
  std::string payload;
  const auto put = [&](const void* p, std::size_t n) { payload.append(static_cast<const char*>(p), n); };
  for (const std::string* s : {&h.hmco_version, &h.git_commit, &h.command_line, &h.shard, &h.config_toml}) {
    const auto n = static_cast<std::uint32_t>(s->size());
    put(&n, 4);
    put(s->data(), s->size());
  }
  for (i64 v : {h.shape.runs, h.shape.replicates, h.shape.updates, h.shape.params, h.shape.agents, h.shape.episodes,
                h.first_run, h.end_run})
    put(&v, 8);
  const auto outputs = static_cast<std::uint32_t>(h.shape.outputs.size());  // the scenario outputs (format 2)
  put(&outputs, 4);
  for (const OutputColumn& c : h.shape.outputs) {
    const auto n = static_cast<std::uint32_t>(c.name.size());
    put(&n, 4);
    put(c.name.data(), c.name.size());
    const std::uint8_t per_update = c.per_update ? 1 : 0;
    put(&per_update, 1);
  }
  std::ofstream out(path, std::ios::binary);
  const std::uint32_t version = format, length = static_cast<std::uint32_t>(payload.size()),
                      crc = crc32_update(0, payload.data(), payload.size());
  out.write(kJournalMagic, 8);
  out.write(reinterpret_cast<const char*>(&version), 4);
  out.write(reinterpret_cast<const char*>(&length), 4);
  out.write(reinterpret_cast<const char*>(&crc), 4);
  out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
}

std::string scan_error(const fs::path& path) {
  try {
    scan_journal(path.string());
  } catch (const FormatError& e) {
    return e.what();
  }
  return "(no FormatError)";
}

std::string create_error(const fs::path& path, const JournalHeader& h) {
  try {
    JournalWriter::create(path.string(), h);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

// One header field one past its limit, the text the writer's and the reader's messages name it by.
struct PastTheLimit {
  const char* name;
  std::function<void(JournalHeader&)> apply;
  std::string named;
  bool texts = false;  // the case is about a text: start from texts at their limit
};

std::vector<PastTheLimit> past_each_limit() {
  const auto n = [](i64 v) { return std::to_string(v); };
  return {
      {"runs", [](JournalHeader& h) { h.shape.runs = limits::kMaxRuns + limits::kMaxReplicates; h.end_run = h.shape.runs; },
       "runs = " + n(limits::kMaxRuns + limits::kMaxReplicates) + ", allowed [1, " + n(limits::kMaxRuns) + "]"},
      {"replicates", [](JournalHeader& h) { h.shape.replicates = limits::kMaxReplicates + 1; },
       "replicates = " + n(limits::kMaxReplicates + 1) + ", allowed [1, " + n(limits::kMaxReplicates) + "]"},
      {"cells",
       [](JournalHeader& h) {
         h.shape.replicates = 1;
         h.shape.runs = limits::kMaxCells + 1;
         h.first_run = 0;
         h.end_run = 1;
       },
       "cells (runs / replicates) = " + n(limits::kMaxCells + 1) + ", allowed [1, " + n(limits::kMaxCells) + "]"},
      {"trace rows", [](JournalHeader& h) { h.shape.updates = limits::kMaxTraceRows + 1; },
       "updates (trace rows) = " + n(limits::kMaxTraceRows + 1) + ", allowed [1, " + n(limits::kMaxTraceRows) + "]"},
      {"params", [](JournalHeader& h) { h.shape.params = limits::kMaxParams + 1; },
       "params = " + n(limits::kMaxParams + 1) + ", allowed [1, " + n(limits::kMaxParams) + "]"},
      {"agents", [](JournalHeader& h) { h.shape.agents = limits::kMaxAgents + 1; },
       "agents = " + n(limits::kMaxAgents + 1) + ", allowed [1, " + n(limits::kMaxAgents) + "]"},
      {"episodes", [](JournalHeader& h) { h.shape.episodes = limits::kMaxEpisodes + 1; },
       "episodes = " + n(limits::kMaxEpisodes + 1) + ", allowed [0, " + n(limits::kMaxEpisodes) + "]"},
      {"config text", [](JournalHeader& h) { h.config_toml.push_back('t'); },
       n(limits::kMaxTextBytes + 1) + " bytes, allowed at most " + n(limits::kMaxTextBytes), true},
      {"command line", [](JournalHeader& h) { h.command_line.push_back('c'); },
       n(limits::kMaxTextBytes + 1) + " bytes, allowed at most " + n(limits::kMaxTextBytes), true},
  };
}

TEST(StudyLimits, JournalAtEveryLimitAtOnceReadsBack) {
  const fs::path path = testing::scratch_dir() / "limits.h5.partial";
  const JournalHeader h = header_at_the_limits();
  const RunRecord last = one_row_record(h.shape, limits::kMaxRuns - 1), other = one_row_record(h.shape, h.first_run);
  {
    JournalWriter w = JournalWriter::create(path.string(), h);
    w.append(last);
    w.append(other);
    w.append_progress({12.5, 14, 2, 8});
    w.close();
  }
  const JournalScan scan = scan_journal(path.string());
  EXPECT_EQ(scan.tail_problem, "");
  EXPECT_EQ(scan.runs_done, 2);
  EXPECT_EQ(scan.header.shape.runs, limits::kMaxRuns);
  EXPECT_EQ(scan.header.shape.replicates, limits::kMaxReplicates);
  EXPECT_EQ(scan.header.shape.updates, limits::kMaxTraceRows);
  EXPECT_EQ(scan.header.shape.params, limits::kMaxParams);
  EXPECT_EQ(scan.header.shape.agents, limits::kMaxAgents);
  EXPECT_EQ(scan.header.shape.episodes, limits::kMaxEpisodes);
  EXPECT_EQ(scan.header.config_toml, h.config_toml);
  EXPECT_EQ(scan.header.command_line, h.command_line);
  EXPECT_EQ(scan.progress.wall_seconds, 12.5);
  const std::vector<RunOffset> records = records_by_run(scan);
  ASSERT_EQ(records.size(), 2u);
  expect_same(read_journal_record(path.string(), scan, records[0].offset), other);
  expect_same(read_journal_record(path.string(), scan, records[1].offset), last);
  // The scan's memory follows the records found, not the 1e12 runs the header holds.
  EXPECT_LT(scan.records.capacity(), 16u);
}

TEST(StudyLimits, JournalOnePastEachLimitIsRefusedByTheWriterAndTheReader) {
  const fs::path dir = testing::scratch_dir();
  for (const PastTheLimit& past : past_each_limit()) {
    SCOPED_TRACE(past.name);
    JournalHeader h = header_at_the_limits(past.texts);
    past.apply(h);
    const fs::path path = dir / (std::string(past.name) + ".h5.partial");
    EXPECT_THAT(create_error(path, h), AllOf(HasSubstr("not created"), HasSubstr(past.named)));
    EXPECT_FALSE(fs::exists(path));
    write_raw_journal(path, h);  // forged: the reader sees it anyway
    EXPECT_THAT(scan_error(path), HasSubstr(past.named));
  }
}

// A journal of format 1 (fixed zeta and the adapting human's trailer, before scenario outputs) is
// refused with both formats named; --resume shows this message (run_journal.hpp kJournalFormatVersion).
TEST(StudyLimits, OlderJournalFormatIsRefusedNamingIt) {
  const fs::path path = testing::scratch_dir() / "old.h5.partial";
  write_raw_journal(path, header_at_the_limits(false), 1);
  EXPECT_THAT(scan_error(path), HasSubstr("run journal format 1, this hmco reads format 2 (an older hmco wrote it: "
                                          "finish the run with that hmco, or start it again)"));
}

TEST(StudyLimits, ForgedJournalHeaderClaimsAllocateNothing) {
  // A 300-byte journal whose header claims 1e12 runs (at the limit, so it is read) and one whose
  // header claims 2^62: the scan reads the first in bytes proportional to the file, refuses the
  // second, and neither allocates by the claim (a dense index of 1e12 runs would be 8 TB).
  const fs::path dir = testing::scratch_dir();
  JournalHeader h = header_at_the_limits(false);
  write_raw_journal(dir / "claims.h5.partial", h);
  const JournalScan scan = scan_journal((dir / "claims.h5.partial").string());
  EXPECT_EQ(scan.runs_done, 0);
  EXPECT_TRUE(scan.records.empty());
  h.shape.runs = i64{1} << 62;
  h.end_run = h.shape.runs;
  write_raw_journal(dir / "huge.h5.partial", h);
  EXPECT_THAT(scan_error(dir / "huge.h5.partial"), HasSubstr("allowed [1, " + std::to_string(limits::kMaxRuns) + "]"));
}

TEST(StudyLimits, ProgressRecordsMustBeFinite) {
  const fs::path path = testing::scratch_dir() / "progress.h5.partial";
  JournalWriter w = JournalWriter::create(path.string(), header_at_the_limits(false));
  for (double bad : {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(), -1.0}) {
    try {
      w.append_progress({bad, 1, 1, 1});
      ADD_FAILURE() << "appended wall_seconds " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("wall_seconds"));
    }
  }
  w.close();
  // Forged: an inf progress record after a good one ends the scan there, like any damaged record.
  std::string frame(24, '\0');
  std::memcpy(frame.data(), "RREC", 4);
  const std::uint32_t kind = 2;
  const std::uint64_t length = 24;
  const double inf = std::numeric_limits<double>::infinity();
  std::string payload(24, '\0');
  std::memcpy(payload.data(), &inf, 8);
  const std::uint32_t crc = crc32_update(0, payload.data(), payload.size());
  std::memcpy(frame.data() + 4, &kind, 4);
  std::memcpy(frame.data() + 8, &length, 8);
  std::memcpy(frame.data() + 16, &crc, 4);
  const i64 before = static_cast<i64>(fs::file_size(path));
  std::ofstream(path, std::ios::binary | std::ios::app) << frame << payload;
  const JournalScan scan = scan_journal(path.string());
  EXPECT_THAT(scan.tail_problem, HasSubstr("wall_seconds = inf"));
  EXPECT_EQ(scan.valid_bytes, before);
  EXPECT_EQ(scan.progress.wall_seconds, 0);
}

// ---- validation ----

std::string config_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    config::load_study_text(text, overrides, "limits.toml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

// "m<i>", or padded with 'a' in front to `length` bytes. (Appended: GCC 12 raises a false
// -Wrestrict on "literal" + a temporary string.)
std::string agent_name(int i, int length = 0) {
  std::string name = "m";
  name += std::to_string(i);
  if (length <= 0) return name;
  std::string padded(static_cast<std::size_t>(length) - name.size(), 'a');
  padded += name;
  return padded;
}

std::string agents_text(int n, int name_length = 0) {
  std::string out;
  for (int i = 0; i < n; ++i) {
    out += "[[agents]]\nname = \"";
    out += agent_name(i, name_length);
    out += "\"\n";
  }
  return out;
}

std::string values_text(i64 n) {
  std::string out = "[";
  for (i64 i = 0; i < n; ++i) out += (i ? ", " : "") + std::to_string(0.01 + 1e-9 * static_cast<double>(i));
  return out + "]";
}

constexpr const char* kJoystick = "[scenario]\nkind = \"joystick\"\nhorizon = 1\n";

TEST(StudyLimits, ValidationAcceptsEachLimitAndRefusesOnePastNamingKeyAndRange) {
  const std::string base = kJoystick;
  const auto accepted = [&](const std::string& text, const std::vector<std::string>& set = {}) {
    EXPECT_EQ(config_error(text, set), "(no ConfigError)");
  };
  // study.replicates
  accepted(base, {"study.replicates=" + std::to_string(limits::kMaxReplicates)});
  EXPECT_THAT(config_error(base, {"study.replicates=" + std::to_string(limits::kMaxReplicates + 1)}),
              AllOf(HasSubstr("study.replicates = 10000001"), HasSubstr("allowed [1, 1e7]")));
  // learning.max_updates, learning.max_episodes
  accepted(base, {"learning.max_updates=" + std::to_string(limits::kMaxUpdates),
                  "learning.max_episodes=" + std::to_string(limits::kMaxEpisodes)});
  EXPECT_THAT(config_error(base, {"learning.max_updates=" + std::to_string(limits::kMaxUpdates + 1)}),
              AllOf(HasSubstr("learning.max_updates = 100001"), HasSubstr("allowed [1, 100000]")));
  EXPECT_THAT(config_error(base, {"learning.max_episodes=" + std::to_string(limits::kMaxEpisodes + 1)}),
              AllOf(HasSubstr("learning.max_episodes = 1000000000001"), HasSubstr("allowed [1, 1e12]")));
  // params: four 32×32 rbf agents are 4096 parameters; a fifth agent's one more is refused
  std::string rbf = base;
  for (int i = 0; i < 4; ++i) rbf += "[[agents]]\nname = \"r" + std::to_string(i) + "\"\npolicy = \"rbf\"\nrbf_grid = 32\n";
  accepted(rbf);
  EXPECT_THAT(config_error(rbf + "[[agents]]\nname = \"one\"\n"),
              AllOf(HasSubstr("agents: 4097 learned parameters"), HasSubstr("allowed at most 4096")));
  // agents (4096 at the limit: StudyLimits.ResultFileAtTheLimitsReadsBack)
  EXPECT_THAT(config_error(base + agents_text(static_cast<int>(limits::kMaxAgents) + 1)),
              AllOf(HasSubstr("agents: 4097 agents"), HasSubstr("allowed at most 4096")));
  // name length: study.name and agent names
  accepted(base + "[study]\nname = \"" + std::string(100, 's') + "\"\n" + agents_text(1, 100));
  EXPECT_THAT(config_error(base + agents_text(1, 101)),
              AllOf(HasSubstr("agents[0].name"), HasSubstr("101 characters long"), HasSubstr("1 to 100 characters")));
  EXPECT_THAT(config_error(base + "[study]\nname = \"" + std::string(101, 's') + "\"\n"),
              AllOf(HasSubstr("study.name"), HasSubstr("101 characters long"), HasSubstr("1 to 100 characters")));
  // sweep axes: one value each on 64 (65) agents' sigma
  const auto axes = [&](int n) {
    std::string text = base + agents_text(n) + "[sweep]\n";
    for (int i = 0; i < n; ++i) text += "\"agents.m" + std::to_string(i) + ".sigma\" = [0.2]\n";
    return text;
  };
  accepted(axes(static_cast<int>(limits::kMaxSweepAxes)));
  EXPECT_THAT(config_error(axes(static_cast<int>(limits::kMaxSweepAxes) + 1)),
              AllOf(HasSubstr("sweep has 65 axes"), HasSubstr("allowed at most 64")));
  // cells: one past is refused before anything is expanded
  EXPECT_THAT(config_error(base + "[sweep]\n\"agents.machine.sigma\" = " + values_text(1001) +
                           "\n\"scenario.twist_deg\" = " + values_text(1000) + "\n"),
              AllOf(HasSubstr("sweep expands to more than 1000000 cells"), HasSubstr("allowed at most 1000000")));
  // runs = cells × replicates: 1e5 cells × 1e7 replicates at the limit (and a 100 000-value axis,
  // expanded in linear time: quadratic, this took over 9 minutes), one cell more past it
  accepted(base + "[sweep]\n\"agents.machine.sigma\" = " + values_text(100000) + "\n",
           {"study.replicates=" + std::to_string(limits::kMaxReplicates)});
  EXPECT_THAT(config_error(base + "[sweep]\n\"agents.machine.sigma\" = " + values_text(100001) + "\n",
                           {"study.replicates=" + std::to_string(limits::kMaxReplicates)}),
              AllOf(HasSubstr("study.replicates = 10000000 with 100001 sweep cells makes 1000010000000 runs"),
                    HasSubstr("allowed at most 1e12 runs"), HasSubstr("study.replicates in [1, 9999900]")));
  // text bytes: the study text, one --set
  const std::string padded = base + "# " + std::string(static_cast<std::size_t>(limits::kMaxTextBytes) - base.size() - 3, 'x') + "\n";
  ASSERT_EQ(static_cast<i64>(padded.size()), limits::kMaxTextBytes);
  accepted(padded);
  EXPECT_THAT(config_error(padded + " "), AllOf(HasSubstr("16777217 bytes"), HasSubstr("at most 16777216")));
  // TOML key parts and nesting
  std::string key = "a";
  for (int i = 1; i < limits::kMaxKeyParts + 1; ++i) key += ".a";
  EXPECT_THAT(config_error(base + key + " = 1\n"), HasSubstr("17 dotted parts, at most 16 allowed"));
  EXPECT_THAT(config_error(base + "x = " + std::string(17, '[') + std::string(17, ']') + "\n"),
              HasSubstr("nested 17 deep, at most 16 allowed"));
}

TEST(StudyLimits, TheResolvedConfigIsHeldToTheTextLimit) {
  // A literal string is written back as a basic string, each backslash doubled: a study file within
  // 16 MiB can resolve to more, and every reader would refuse the config it stores.
  const std::string text = std::string(kJoystick) + "[study]\ndescription = '" +
                           std::string(static_cast<std::size_t>(limits::kMaxTextBytes) / 2 + 16, '\\') + "'\n";
  EXPECT_THAT(config_error(text), AllOf(HasSubstr("resolved study config"), HasSubstr("at most 16777216")));
}

// ---- the result file ----

// A study at the limits a result file can hold in a test: 4096 agents of one parameter each
// (params and agents at their limits), names of 100 bytes, 64 sweep axes, and a resolved config of
// exactly kMaxTextBytes.
Study study_at_the_file_limits() {
  const int name_length = static_cast<int>(limits::kMaxNameLength);
  const std::string agents = agents_text(static_cast<int>(limits::kMaxAgents), name_length);
  std::string sweep = "[sweep]\n";
  for (int i = 0; i < limits::kMaxSweepAxes; ++i) {
    sweep += "\"agents.";
    sweep += agent_name(i, name_length);
    sweep += ".sigma\" = [0.2]\n";
  }
  const auto text = [&](std::size_t description) {
    return std::string(kJoystick) + "[learning]\nmax_updates = 1\nsync = true\nn_min = 2\nn_max = 2\n[study]\nname = \"" +
           std::string(static_cast<std::size_t>(limits::kMaxNameLength), 's') + "\"\ndescription = \"" +
           std::string(description, 'd') + "\"\n" + agents + sweep;
  };
  const std::size_t without = config::load_study_text(text(0), {}, "limits.toml").resolved_toml.size();
  Study s = config::load_study_text(text(static_cast<std::size_t>(limits::kMaxTextBytes) - without), {}, "limits.toml");
  EXPECT_EQ(static_cast<i64>(s.resolved_toml.size()), limits::kMaxTextBytes);
  return s;
}

TEST(StudyLimits, ResultFileAtTheLimitsReadsBackThroughTheJournal) {
  const fs::path dir = testing::scratch_dir();
  const Study study = study_at_the_file_limits();
  ASSERT_EQ(study.num_agents(), limits::kMaxAgents);
  ASSERT_EQ(study.num_params(), limits::kMaxParams);
  ASSERT_EQ(static_cast<i64>(study.axes.size()), limits::kMaxSweepAxes);
  RunMetadata meta = testing::sample_metadata();
  meta.command_line = std::string(static_cast<std::size_t>(limits::kMaxTextBytes), 'c');
  const RecordShape shape = record_shape(study);
  JournalHeader h;
  h.hmco_version = meta.version;
  h.command_line = meta.command_line;
  h.config_toml = study.resolved_toml;
  h.shape = shape;
  h.end_run = shape.runs;
  const fs::path journal = dir / "limits.h5.partial", file = dir / "limits.h5";
  {
    JournalWriter w = JournalWriter::create(journal.string(), h);
    w.append(one_row_record(shape, 0));
    w.close();
  }
  const JournalScan scan = scan_journal(journal.string());
  ASSERT_EQ(scan.runs_done, 1);
  EXPECT_EQ(write_result_from_journal(journal.string(), scan, study, meta, file.string(), true), 1);
  const ResultFile f = read_results(file.string());
  EXPECT_EQ(f.agents, limits::kMaxAgents);
  EXPECT_EQ(f.params, limits::kMaxParams);
  EXPECT_EQ(static_cast<i64>(f.axes.size()), limits::kMaxSweepAxes);
  EXPECT_EQ(f.study_name, std::string(100, 's'));
  EXPECT_EQ(f.agent_names.back().size(), 100u);
  EXPECT_EQ(f.config_toml, study.resolved_toml);
  EXPECT_EQ(f.meta.command_line, meta.command_line);
  EXPECT_EQ(f.theta_final, one_row_record(shape, 0).theta_final);
}

TEST(StudyLimits, ResultWriterRefusesAStudyPastTheLimits) {
  const fs::path dir = testing::scratch_dir();
  Study study = testing::sample_study();  // built in code, past every validation
  const auto refusal = [&](const Study& s, const RunMetadata& meta) -> std::string {
    try {
      ResultWriter w((dir / "past.h5").string(), s, meta);
    } catch (const std::invalid_argument& e) {
      EXPECT_FALSE(fs::exists(dir / "past.h5"));
      return e.what();
    }
    return "(no std::invalid_argument)";
  };
  Study replicates = study;
  replicates.replicates = static_cast<int>(limits::kMaxReplicates + 1);
  EXPECT_THAT(refusal(replicates, testing::sample_metadata()), HasSubstr("replicates = 10000001, allowed [1, 10000000]"));
  Study name = study;
  name.name = std::string(101, 'n');
  EXPECT_THAT(refusal(name, testing::sample_metadata()), HasSubstr("101 bytes, allowed at most 100"));
  Study config = study;
  config.resolved_toml.assign(static_cast<std::size_t>(limits::kMaxTextBytes) + 1, 'x');
  EXPECT_THAT(refusal(config, testing::sample_metadata()), HasSubstr("16777217 bytes, allowed at most 16777216"));
  RunMetadata command = testing::sample_metadata();
  command.command_line.assign(static_cast<std::size_t>(limits::kMaxTextBytes) + 1, 'c');
  EXPECT_THAT(refusal(study, command), HasSubstr("16777217 bytes, allowed at most 16777216"));
}

// Replaces dimension scale `name` of a valid file by an (unallocated) int64 dataset of length n.
void set_dimension_length(const std::string& path, Dim d, hsize_t n) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const std::string name(dim_name(d));
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0) {
    ASSERT_GE(H5Ldelete(file, name.c_str(), H5P_DEFAULT), 0);
  }
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  const hsize_t chunk = 1024;
  H5Pset_chunk(dcpl, 1, &chunk);
  const hid_t ds = H5Dcreate2(file, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  ASSERT_GE(ds, 0);
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  ASSERT_GE(H5Fclose(file), 0);
  stamp_file_checksum(path);
}

TEST(StudyLimits, ResultReaderRefusesEachDimensionPastItsLimit) {
  const fs::path dir = testing::scratch_dir();
  const Study study = testing::sample_study();
  const std::string valid = (dir / "valid.h5").string();
  {
    ResultWriter w(valid, study, testing::sample_metadata());
    for (i64 run = 0; run < study.num_runs(); ++run) w.write(testing::sample_record(study, run));
    w.finish(testing::sample_metadata());
  }
  for (int i = 0; i < kNumDims; ++i) {
    const Dim d = static_cast<Dim>(i);
    SCOPED_TRACE(std::string(dim_name(d)));
    const auto error_at = [&](hsize_t n) {
      const std::string path = (dir / (std::string(dim_name(d)) + std::to_string(n) + ".h5")).string();
      fs::copy_file(valid, path, fs::copy_options::overwrite_existing);
      set_dimension_length(path, d, n);
      try {
        read_results(path);
      } catch (const FormatError& e) {
        return std::string(e.what());
      }
      return std::string("(no FormatError)");
    };
    const std::string limit = "allowed at most " + std::to_string(dim_max(d));
    const std::string past = error_at(static_cast<hsize_t>(dim_max(d)) + 1);
    EXPECT_THAT(past, AllOf(HasSubstr("dimension '" + std::string(dim_name(d)) + "' has length " +
                                      std::to_string(dim_max(d) + 1)), HasSubstr(limit)));
    // At the limit the length itself is accepted: what fails is the rest of the (edited) file.
    EXPECT_THAT(error_at(static_cast<hsize_t>(dim_max(d))), Not(HasSubstr(limit)));
  }
}

TEST(StudyLimits, SummaryOfAJournalWhoseHeaderDisagreesWithItsConfigIsAFormatError) {
  // A journal's header and the config it stores must describe one study; a forged header (here two
  // params where the config has one) is named as such, never with the writer's internal message.
  const fs::path dir = testing::scratch_dir();
  const Study study = config::load_study_text(std::string(kJoystick) + "[study]\nreplicates = 2\n", {}, "s.toml");
  JournalHeader h;
  h.hmco_version = "0";
  h.config_toml = study.resolved_toml;
  h.shape = record_shape(study);
  h.shape.params = 2;
  h.end_run = h.shape.runs;
  const fs::path journal = dir / "s.h5.partial";
  {
    JournalWriter w = JournalWriter::create(journal.string(), h);
    w.append(one_row_record(h.shape, 0));
    w.close();
  }
  const JournalScan scan = scan_journal(journal.string());
  try {
    write_result_from_journal(journal.string(), scan, study, testing::sample_metadata(), (dir / "s.h5").string(), false);
    ADD_FAILURE() << "no FormatError";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("params: the header says 2, the config 1"), Not(HasSubstr("ResultWriter"))));
  }
  EXPECT_FALSE(fs::exists(dir / "s.h5"));
}

}  // namespace
}  // namespace hmco::results
