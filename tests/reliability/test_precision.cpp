// A precision study ([study.precision], engine/study.hpp; analysis/results/FORMAT.md §4.4) run by the
// hmco program: every run is the run of the fixed study with replicates = max_replicates at the same
// (cell, replicate), bit for bit; the file holds the cells' outcome the rule gives, whose estimate
// and CI are `hmco summarize`'s own `within`; a run killed at any point resumes to the same file;
// the rule's keys are checked with messages naming the key and its range; shards split the cells
// and merge into the unsharded file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "analysis/results/result_reader.hpp"
#include "analysis/summary/summarize.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/study_loader.hpp"
#include "tests/reliability/mid_study.hpp"

namespace hmco::reliability {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string precision_toml() { return std::string(hmco::test::source_dir()) + "/tests/reliability/data/precision_study.toml"; }

std::vector<std::string> run_argv(const fs::path& out, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv{hmco::test::hmco_exe(), "run", precision_toml(), "-o", out.string(), "-q",
                                "--checkpoint-runs", "10", "--checkpoint-seconds", "1000"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

results::ResultFile run_and_read(const fs::path& dir, const std::string& name, const std::vector<std::string>& extra) {
  const fs::path out = dir / (name + ".h5");
  const Outcome o = run(run_argv(out, extra), dir, name);
  EXPECT_TRUE(exited_cleanly(o));
  EXPECT_EQ(o.code, 0) << o.err;
  return results::read_results(out.string());
}

// The per-run values of run `i` of `a` and run `j` of `b` are bit-identical ("" if so).
std::string run_difference(const results::ResultFile& a, std::int64_t i, const results::ResultFile& b, std::int64_t j) {
  const auto same = [](const auto& x, const auto& y, std::int64_t xi, std::int64_t yi, std::int64_t width) {
    return std::memcmp(&x[static_cast<std::size_t>(xi * width)], &y[static_cast<std::size_t>(yi * width)],
                       static_cast<std::size_t>(width) * sizeof(x[0])) == 0;
  };
  const std::int64_t U = a.updates, P = a.params, A = a.agents;
  const std::pair<const char*, bool> checks[] = {
      {"status", a.status[i] == b.status[j]},
      {"n_updates", a.n_updates[i] == b.n_updates[j]},
      {"n_episodes", a.n_episodes[i] == b.n_episodes[j]},
      {"n_steps", a.n_steps[i] == b.n_steps[j]},
      {"n_skipped_loops", a.n_skipped_loops[i] == b.n_skipped_loops[j]},
      {"theta_final", same(a.theta_final, b.theta_final, i, j, P)},
      {"theta", same(a.theta, b.theta, i, j, U * P)},
      {"grad", same(a.grad, b.grad, i, j, U * P)},
      {"return_mean", same(a.return_mean, b.return_mean, i, j, U)},
      {"n_loop_episodes", same(a.n_loop_episodes, b.n_loop_episodes, i, j, U)},
      {"sigma", same(a.sigma, b.sigma, i, j, U * A)}};
  for (const auto& [name, ok] : checks)
    if (!ok) return name;
  for (std::size_t o = 0; o < a.outputs.size(); ++o) {
    const std::int64_t width = a.outputs[o].per_update ? U : 1;
    if (!same(a.output_values[o], b.output_values[o], i, j, width)) return a.outputs[o].name;
  }
  return "";
}

class PrecisionStreams : public ::testing::TestWithParam<const char*> {};

// Both stream kinds: independent (stream = cell · max_replicates + replicate) and paired (= replicate).
TEST_P(PrecisionStreams, EveryRunEqualsTheFixedStudysRunOfTheSameCellAndReplicate) {
  const fs::path dir = scratch_dir();
  const std::string streams = std::string("study.streams=\"") + GetParam() + "\"";
  const results::ResultFile precise =
      run_and_read(dir, "precise", {"--set", streams, "--set", "study.precision.half_width=0.15", "--threads", "2"});
  // The same study without the rule, replicates = max_replicates, on other threads and lanes.
  std::string fixed_toml = read_text(precision_toml());
  const std::size_t at = fixed_toml.find("[study.precision]");
  fixed_toml.erase(at, fixed_toml.find("[scenario]") - at);
  {
    std::ofstream(dir / "fixed.toml") << fixed_toml;
  }
  const Outcome o = run({hmco::test::hmco_exe(), "run", (dir / "fixed.toml").string(), "-o", (dir / "fixed.h5").string(),
                         "-q", "--set", "study.replicates=60", "--set", streams, "--threads", "1", "--lanes", "7"},
                        dir, "fixed");
  ASSERT_EQ(o.code, 0) << o.err;
  const results::ResultFile fixed = results::read_results((dir / "fixed.h5").string());

  ASSERT_TRUE(precise.precision.has_value());
  ASSERT_EQ(precise.cells, fixed.cells);
  EXPECT_EQ(precise.replicates, 60);
  EXPECT_LT(precise.runs, fixed.runs) << "some cell must stop early for the test to say anything";
  const std::vector<std::int64_t> first = precise.precision->cells.first_runs();
  for (std::int64_t i = 0; i < precise.runs; ++i) {
    const std::int64_t c = precise.cell[static_cast<std::size_t>(i)], r = precise.replicate[static_cast<std::size_t>(i)];
    ASSERT_EQ(r, i - first[static_cast<std::size_t>(c)]) << "runs are cell-major, replicates 0, 1, … in each cell";
    ASSERT_EQ(run_difference(precise, i, fixed, c * 60 + r), "") << "run " << i << " (cell " << c << ", replicate " << r << ")";
  }
}

INSTANTIATE_TEST_SUITE_P(Streams, PrecisionStreams, ::testing::Values("independent", "paired"));

// The file's cell outcome is the rule's, and its estimate and CI are summarize's `within` of the cell.
struct Target {
  const char* half_width;
  bool adapting_human;  // the optimum then reads a per-run output (human_x_final): it is held too
};

class PrecisionTarget : public ::testing::TestWithParam<Target> {};

// Half-width 0.12 (0.15 with an adapting human): cells stop early (precision met); 0.05: every cell
// runs to max_replicates.
TEST_P(PrecisionTarget, CellsStopByTheRuleAndStoreSummarizesWithinShare) {
  const fs::path dir = scratch_dir();
  const std::string target = GetParam().half_width;
  std::vector<std::string> args{"--set", "study.precision.half_width=" + target, "--threads", "2"};
  if (GetParam().adapting_human)
    args.insert(args.end(), {"--set", "human.adapt=\"two_state\"", "--set", "human.rate_slow=0.05"});
  const results::ResultFile f = run_and_read(dir, "precise", args);
  if (GetParam().adapting_human) ASSERT_NE(f.output("human_x_final"), nullptr);
  ASSERT_TRUE(f.precision.has_value());
  const results::FilePrecision& p = *f.precision;
  EXPECT_EQ(p.metric, "share_within");
  EXPECT_EQ(p.half_width, std::stod(target));
  EXPECT_EQ(p.confidence, 0.95);
  EXPECT_EQ(p.batch, 10);
  const std::vector<summary::CellSummary> rows = summary::summarize(f);
  std::int64_t total = 0;
  bool some_met_early = false;
  for (std::size_t c = 0; c < rows.size(); ++c) {
    const std::int64_t n = p.cells.replicates[c];
    total += n;
    EXPECT_EQ(rows[c].runs, n);
    EXPECT_TRUE(n % p.batch == 0 || n == p.max_replicates) << "cell " << c;
    const summary::Share& w = rows[c].within;
    EXPECT_EQ(p.cells.estimate[c], w.p) << "cell " << c;
    EXPECT_EQ(p.cells.half_width[c], (w.high - w.low) / 2) << "cell " << c;
    if (p.cells.stop[c] == results::StopReason::kPrecisionMet) {
      EXPECT_LE(p.cells.half_width[c], p.half_width) << "cell " << c;
      some_met_early = some_met_early || n < p.max_replicates;
    } else {
      ASSERT_EQ(p.cells.stop[c], results::StopReason::kMaxReplicates) << "cell " << c;
      EXPECT_EQ(n, p.max_replicates);
      EXPECT_FALSE(p.cells.half_width[c] <= p.half_width) << "cell " << c;
    }
  }
  EXPECT_EQ(total, f.runs);
  if (target != "0.05") EXPECT_TRUE(some_met_early) << "the study must have a cell that stops before max_replicates";
  else EXPECT_EQ(f.runs, f.cells * p.max_replicates) << "no cell reaches a half-width of " << target;
}

INSTANTIATE_TEST_SUITE_P(Targets, PrecisionTarget,
                         ::testing::Values(Target{"0.12", false}, Target{"0.05", false}, Target{"0.15", true}),
                         [](const auto& info) {
                           if (info.param.adapting_human) return "MetWithAdaptingHuman";
                           return std::string(info.param.half_width) == "0.05" ? "MaxReplicates" : "Met";
                         });

// A journal cut after any number of its records (what a kill leaves: the first runs appended, whole
// batches or not) resumes to the uninterrupted file.
TEST(Precision, ResumeFromAnyPrefixOfTheJournalEqualsUninterrupted) {
  const fs::path dir = scratch_dir();
  const fs::path ref = dir / "ref.h5";
  ASSERT_EQ(run(run_argv(ref, {"--threads", "2"}), dir, "reference").code, 0);
  const fs::path complete = dir / "complete.partial";
  {
    const fs::path work = dir / "work.h5";
    const Outcome o = run(run_argv(work, {"--threads", "2"}), dir, "journal", {"HMCO_TEST_FAULT=h5_create:1"});
    ASSERT_EQ(o.code, 1) << o.err;
    fs::rename(journal_of(work), complete);
  }
  const std::vector<std::int64_t> offsets = record_offsets(results::scan_journal(complete.string()));
  ASSERT_EQ(static_cast<std::int64_t>(offsets.size()), results::read_results(ref.string()).runs);
  for (const std::size_t keep : {std::size_t{0}, std::size_t{1}, std::size_t{10}, std::size_t{29}, std::size_t{30},
                                 std::size_t{95}, offsets.size() - 1, offsets.size()}) {
    SCOPED_TRACE("journal cut after " + std::to_string(keep) + " records");
    const fs::path out = output_in(dir / ("cut" + std::to_string(keep)));
    fs::copy_file(complete, journal_of(out));
    if (keep < offsets.size()) fs::resize_file(journal_of(out), static_cast<std::uintmax_t>(offsets[keep]));
    const Outcome o = run(run_argv(out, {"--resume", "--threads", "1", "--lanes", "3"}), dir, "resumed");
    ASSERT_TRUE(exited_cleanly(o));
    ASSERT_EQ(o.code, 0) << o.err;
    EXPECT_EQ(compare_results(ref, out), "");
    EXPECT_EQ(h5diff_datasets(ref, out, dir), "");
    EXPECT_THAT(files_in(out.parent_path()), ElementsAre("out.h5"));
  }
}

TEST(Precision, SigkillThenResumeEqualsUninterrupted) {
  const fs::path dir = scratch_dir(), out = output_in(dir), ref = dir / "ref.h5";
  ASSERT_EQ(run(run_argv(ref, {"--threads", "2"}), dir, "reference").code, 0);
  const Pace slow{{precision_toml(), 180}, {"--threads", "1", "--lanes", "1"}};
  std::optional<Attempt> attempt;
  for (int min_runs : {15, 5, 1}) {
    remove_output(out);
    attempt = act_when_journal_holds(slow, run_argv(out, slow.args), dir, journal_of(out), min_runs,
                                     [](Child& c) { c.signal(SIGKILL); }, "killed");
    if (attempt) break;
  }
  if (!attempt) GTEST_SKIP() << "the study always ended before it could be killed";
  ASSERT_EQ(attempt->outcome.code, 128 + SIGKILL) << attempt->outcome.err;
  EXPECT_FALSE(fs::exists(out));
  // The journal summarizes as the fixed layout of max_replicates per cell, the runs not computed pending.
  const Outcome summary = run({hmco::test::hmco_exe(), "summarize", journal_of(out).string()}, dir, "summary");
  EXPECT_EQ(summary.code, 0) << summary.err;
  EXPECT_THAT(summary.out, HasSubstr("unfinished: "));
  const Outcome resumed = run(run_argv(out, {"--resume", "--threads", "2"}), dir, "resumed");
  ASSERT_TRUE(exited_cleanly(resumed));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(compare_results(ref, out), "");
  EXPECT_EQ(h5diff_datasets(ref, out, dir), "");
}

// Every rule of [study.precision] is refused with a message naming the key and its allowed range.
TEST(Precision, BadKeysAreRefusedNamingTheKeyAndTheRange) {
  const std::string base = read_text(precision_toml());
  const struct {
    std::vector<std::string> set;
    std::string key, says;
  } cases[] = {
      {{"study.precision.half_width=0"}, "study.precision.half_width", "(0, 0.5]"},
      {{"study.precision.half_width=0.6"}, "study.precision.half_width", "(0, 0.5]"},
      {{"study.precision.half_width=\"x\""}, "study.precision.half_width", ""},
      {{"study.precision.max_replicates=0"}, "study.precision.max_replicates", "allowed [1, 1e7]"},
      {{"study.precision.max_replicates=20000000"}, "study.precision.max_replicates", "allowed [1, 1e7]"},
      {{"study.precision.batch=0"}, "study.precision.batch", "[1, study.precision.max_replicates]"},
      {{"study.precision.batch=61"}, "study.precision.batch", "allowed [1, 60]"},
      {{"study.precision.metric=\"mean\""}, "study.precision.metric", "\"share_within\""},
      {{"study.replicates=10"}, "study.replicates", "must equal study.precision.max_replicates = 60"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.set.front());
    try {
      config::load_study_text(base, c.set, "precision_study.toml");
      ADD_FAILURE() << "accepted";
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.key(), c.key);
      EXPECT_THAT(e.message(), HasSubstr(c.key));
      EXPECT_THAT(e.message(), HasSubstr(c.says));
    }
  }
  {  // an unknown key of the table, named with the keys it may hold
    std::string text = base;
    text.insert(text.find("batch = 10"), "confidence = 0.9\n");
    try {
      config::load_study_text(text, {}, "precision_study.toml");
      ADD_FAILURE() << "study.precision.confidence accepted";
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.key(), "study.precision.confidence");
      EXPECT_THAT(e.message(), HasSubstr("allowed keys here are metric, half_width, max_replicates, batch"));
    }
  }
  for (const std::string key : {"half_width", "max_replicates"}) {  // required in the table
    std::string text = base;
    const std::size_t line = text.find(key + " = ");
    text.erase(line, text.find('\n', line) - line);
    try {
      config::load_study_text(text, {}, "precision_study.toml");
      ADD_FAILURE() << key << " missing was accepted";
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.key(), "study.precision." + key);
      EXPECT_THAT(e.message(), HasSubstr("required with [study.precision]: allowed"));
    }
  }
  // study.replicates equal to max_replicates is the same study; the resolved config states the rule.
  const hmco::Study same = config::load_study_text(base, {"study.replicates=60"}, "precision_study.toml");
  const hmco::Study plain = config::load_study_text(base, {}, "precision_study.toml");
  EXPECT_EQ(same.resolved_toml, plain.resolved_toml);
  EXPECT_THAT(plain.resolved_toml, HasSubstr("batch = 10"));
  EXPECT_THAT(plain.resolved_toml, HasSubstr("metric = \"share_within\""));
  EXPECT_EQ(plain.replicates, 60);
  EXPECT_EQ(config::load_study_text(plain.resolved_toml, {}, "resolved").resolved_toml, plain.resolved_toml);
}

TEST(Precision, PlanSaysTheRunCountIsAMaximum) {
  const fs::path dir = scratch_dir();
  const Outcome plan = run({hmco::test::hmco_exe(), "plan", precision_toml()}, dir, "plan");
  ASSERT_EQ(plan.code, 0) << plan.err;
  EXPECT_THAT(plan.out, HasSubstr("runs: at most 180 (3 cells × 60 max_replicates; a maximum"));
  EXPECT_THAT(plan.out, HasSubstr("work: at most 180 runs (cells × max_replicates)"));
}

// Shards split the cells (each cell's batches in one shard); merging them gives the unsharded file.
TEST(Precision, ShardsSplitCellsAndMergeIntoTheUnshardedFile) {
  const fs::path dir = scratch_dir(), ref = dir / "ref.h5";
  ASSERT_EQ(run(run_argv(ref, {"--threads", "2"}), dir, "reference").code, 0);
  for (const int n : {2, 3}) {
    SCOPED_TRACE(std::to_string(n) + " shards");
    std::vector<std::string> merge{hmco::test::hmco_exe(), "merge", "-o", (dir / ("merged" + std::to_string(n) + ".h5")).string()};
    std::int64_t runs = 0;
    for (int i = n - 1; i >= 0; --i) {  // inputs in any order
      const fs::path shard = dir / ("shard" + std::to_string(i) + "of" + std::to_string(n) + ".h5");
      const Outcome o = run(run_argv(shard, {"--shard", std::to_string(i) + "/" + std::to_string(n)}), dir, "shard");
      ASSERT_EQ(o.code, 0) << o.err;
      const results::ResultFile f = results::read_results(shard.string());
      ASSERT_TRUE(f.precision.has_value());
      for (std::int64_t c = 0; c < f.cells; ++c) {  // its cells [i·C/n, (i+1)·C/n) only
        const bool own = c >= i * f.cells / n && c < (i + 1) * f.cells / n;
        EXPECT_EQ(f.precision->cells.replicates[static_cast<std::size_t>(c)] > 0, own) << "cell " << c;
        EXPECT_EQ(f.precision->cells.stop[static_cast<std::size_t>(c)] == results::StopReason::kNone, !own);
      }
      runs += f.runs;
      merge.push_back(shard.string());
    }
    const Outcome merged = run(merge, dir, "merge");
    ASSERT_EQ(merged.code, 0) << merged.err;
    EXPECT_EQ(compare_results(ref, merge[3]), "");
    EXPECT_EQ(h5diff_datasets(ref, merge[3], dir), "");
    EXPECT_EQ(runs, results::read_results(ref.string()).runs);
    // A shard left out is named, and nothing is written.
    const fs::path partial = dir / ("partial" + std::to_string(n) + ".h5");
    const Outcome missing = run({hmco::test::hmco_exe(), "merge", "-o", partial.string(), merge[4]}, dir, "missing");
    EXPECT_EQ(missing.code, 2) << missing.err;
    EXPECT_THAT(missing.err, HasSubstr("a shard is missing"));
    EXPECT_FALSE(fs::exists(partial));
  }
  const Outcome too_many = run(run_argv(output_in(dir / "many"), {"--shard", "0/4"}), dir, "too_many");
  EXPECT_EQ(too_many.code, 2);
  EXPECT_THAT(too_many.err, HasSubstr("0 ≤ I < N ≤ 3 (the study's cells: a precision study is split by cell)"));
  EXPECT_TRUE(files_in(dir / "many" / "o").empty());
}

}  // namespace
}  // namespace hmco::reliability
