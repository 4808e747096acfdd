// The hmco program with scenario plugins (studies/cli/plugins.hpp): libraries it refuses, each with
// exit 2 and a message naming the path and the reason; `--plugin` before or after the subcommand
// and HMCO_PLUGINS; every command on a plugin's study — keys, plan, run, summarize and merge (the
// last two without the plugin), --shard, a failed run resumed with the printed command, and the
// same file for any thread or lane count and instruction-set level.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "engine/isa.hpp"
#include "tests/reliability/study_fixtures.hpp"
#include "tests/test_paths.hpp"

namespace hmco::reliability {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

fs::path plugins_dir() { return fs::path(hmco::test::binary_dir()) / "plugins"; }
std::string bandit() { return (plugins_dir() / "libhmco_bandit.so").string(); }
std::string reach() { return (plugins_dir() / "libhmco_reach.so").string(); }
std::string bad(const std::string& name) { return (plugins_dir() / "bad" / ("libhmco_bad_" + name + ".so")).string(); }
std::string bandit_study() { return std::string(hmco::test::source_dir()) + "/tests/plugins/data/bandit.toml"; }
std::string reach_study() { return std::string(hmco::test::source_dir()) + "/examples/scenarios/reach/reach.toml"; }
const std::vector<std::string> kSmallReach{"--set", "study.replicates=4", "--set", "learning.max_updates=6",
                                           "--set", "learning.n_max=60", "-q"};

std::vector<std::string> hmco(std::vector<std::string> args) {
  args.insert(args.begin(), hmco::test::hmco_exe());
  return args;
}
std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

class Plugins : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("HMCO_PLUGINS"); }  // only what a test gives its children
};

struct Refusal {
  std::string file, why;
};

TEST_F(Plugins, RefusedWithExitTwoNamingThePathAndTheReason) {
  const fs::path dir = scratch_dir();
  std::ofstream(dir / "text.so") << "not a library\n";
  const std::vector<Refusal> refusals{
      {bad("no_stamp"), "not an hmco plugin: the library defines no hmco_plugin_stamp"},
      {bad("other_version"), "it was built for hmco 0.0.1, this is hmco "},
      {bad("other_abi"), "it was built with another C++ ABI (itanium 1002; libc++ abi 1"},
      {bad("other_layout"), "it was built against other hmco headers (type layout "},
      {bad("other_stamp"), "it was built for another hmco (plugin stamp version 2, this hmco reads version 1)"},
      {bad("no_memory"), "its registration has no memory"},
      {bad("taken_name"), "cannot register its scenario: a scenario named \"seesaw\" is already registered"},
      {(dir / "missing.so").string(), "no such plugin file"},
      {dir.string(), "not a file"},
      {(dir / "text.so").string(), "cannot be loaded as a plugin: "},
  };
  for (const Refusal& r : refusals) {
    const std::string expected = "hmco: plugin " + r.file + ": " + r.why;
    const Outcome flag = run(hmco({"--plugin", r.file, "keys"}), dir, "flag");
    ASSERT_TRUE(exited_cleanly(flag));
    EXPECT_EQ(flag.code, 2) << r.file << "\n" << flag.err;
    EXPECT_THAT(flag.err, HasSubstr(expected));
    EXPECT_EQ(flag.out, "") << "nothing ran";
    const Outcome env = run(hmco({"keys"}), dir, "env", {"HMCO_PLUGINS=" + r.file});
    EXPECT_EQ(env.code, 2) << r.file;
    EXPECT_THAT(env.err, HasSubstr(expected));
    // After a good plugin too, and whatever the subcommand.
    const Outcome second = run(hmco({"run", bandit_study(), "--plugin", bandit(), "--plugin", r.file}), dir, "second");
    EXPECT_EQ(second.code, 2) << r.file;
    EXPECT_THAT(second.err, HasSubstr(expected));
  }
  EXPECT_FALSE(fs::exists(dir / "bandit.h5"));
}

TEST_F(Plugins, LoadedByTheFlagBeforeOrAfterTheSubcommandOrByTheEnvironment) {
  const fs::path dir = scratch_dir();
  const std::string bandit_key = "| `scenario.optimum` | float | m | `0.0` | [-1000, 1000] | (bandit)";
  const Outcome none = run(hmco({"keys"}), dir, "none");
  ASSERT_EQ(none.code, 0);
  EXPECT_THAT(none.out, Not(HasSubstr("`scenario.optimum`")));
  for (const auto& [argv, env] : std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>>{
           {{"--plugin", bandit(), "keys"}, {}},
           {{"keys", "--plugin", bandit()}, {}},
           {{"keys", "--plugin=" + bandit()}, {}},
           {{"keys"}, {"HMCO_PLUGINS=" + bandit()}},
           {{"keys"}, {"HMCO_PLUGINS=::" + bandit() + ":"}},                      // empty entries skipped
           {{"--plugin", bandit(), "keys"}, {"HMCO_PLUGINS=" + bandit()}},        // the same file once
           {{"--plugin", bandit(), "--plugin", bandit(), "keys"}, {}}}) {
    const Outcome o = run(hmco(argv), dir, "keys", env);
    EXPECT_EQ(o.code, 0) << o.err;
    EXPECT_THAT(o.out, HasSubstr(bandit_key));
  }
  const Outcome both = run(hmco({"--plugin", bandit(), "keys", "--plugin", reach()}), dir, "both");
  EXPECT_EQ(both.code, 0) << both.err;
  EXPECT_THAT(both.out, HasSubstr("\"joystick\", \"seesaw\", \"bandit\", \"reach\""));
  EXPECT_THAT(both.out, HasSubstr("| `scenario.human_delay` | float | s | `0.1` | [0, 1], at most 60 steps"));
  // The same library under another name (a symlink) is loaded once; a copy registers the name again.
  fs::create_symlink(bandit(), dir / "link.so");
  fs::copy_file(bandit(), dir / "copy.so");
  EXPECT_EQ(run(hmco({"--plugin", bandit(), "--plugin", (dir / "link.so").string(), "keys"}), dir, "link").code, 0);
  const Outcome copy = run(hmco({"--plugin", bandit(), "--plugin", (dir / "copy.so").string(), "keys"}), dir, "copy");
  EXPECT_EQ(copy.code, 2);
  EXPECT_THAT(copy.err, HasSubstr("hmco: plugin " + (dir / "copy.so").string() +
                                  ": cannot register its scenario: a scenario named \"bandit\" is already registered"));
}

TEST_F(Plugins, PlanRunAndSummarizeTheLastWithoutThePlugin) {
  const fs::path dir = scratch_dir(), out = dir / "bandit.h5";
  const Outcome unknown = run(hmco({"plan", bandit_study()}), dir, "unknown");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("scenario.kind = \"bandit\" is not an allowed value"));
  EXPECT_THAT(unknown.err, HasSubstr("needs it loaded: --plugin PATH or HMCO_PLUGINS"));
  const Outcome plan = run(hmco({"--plugin", bandit(), "plan", bandit_study()}), dir, "plan");
  EXPECT_EQ(plan.code, 0) << plan.err;
  EXPECT_THAT(plan.out, HasSubstr("runs: 8 (1 cells × 8 replicates)"));
  EXPECT_THAT(plan.out, HasSubstr("memory ≤"));
  const Outcome ran = run(hmco({"--plugin", bandit(), "run", bandit_study(), "-o", out.string(), "-q"}), dir, "run");
  ASSERT_EQ(ran.code, 0) << ran.err;
  const Outcome table = run(hmco({"summarize", out.string(), "--csv", (dir / "bandit.csv").string()}), dir, "summary");
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("8/8 runs finished"));
  EXPECT_THAT(table.out, HasSubstr("machine.action mean [m]"));
  EXPECT_THAT(table.out, HasSubstr("return = mean return G of each run's last loop"));
  for (const char* seesaw : {"kd*", "critical", "ζ", "β [deg]"}) EXPECT_THAT(table.out, Not(HasSubstr(seesaw)));
  const std::string csv = read_text(dir / "bandit.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_THAT(header, HasSubstr(",return_final_mean,return_final_median,return_final_q1,return_final_q3,steps_mean,"));
  EXPECT_THAT(csv, HasSubstr(",none,"));  // no optimum
  // Runs of the bandit: 40 updates of a 1-step episode each, θ near its optimum 1.5.
  const results::ResultFile f = results::read_results(out.string());
  for (std::int64_t r = 0; r < f.runs; ++r) EXPECT_NEAR(f.theta_final[static_cast<std::size_t>(r)], 1.5, 0.3);
  // Its declared outputs (tests/scenarios/gaussian_bandit.cpp), described by the file: this process
  // has no bandit registered, yet reads them with their shapes, units and descriptions.
  ASSERT_EQ(f.outputs.size(), 2u);
  EXPECT_EQ(f.outputs[0], (OutputColumn{"mean_action", true, "m", "mean action a over the loop's steps"}));
  EXPECT_EQ(f.outputs[1], (OutputColumn{"optimum_final", false, "m", "the optimum c at the end of the run"}));
  ASSERT_NE(f.output("optimum_final"), nullptr);
  for (double c : *f.output("optimum_final")) EXPECT_EQ(c, 1.5);
  const std::vector<double>& mean_action = *f.output("mean_action");
  EXPECT_TRUE(std::isnan(mean_action[0]));
  EXPECT_NEAR(mean_action[static_cast<std::size_t>(f.n_updates[0])], 1.5, 0.5);
}

TEST_F(Plugins, ShardsOfAPluginWithOutputsMergeWithoutThePluginToTheUnshardedFile) {
  const fs::path dir = scratch_dir();
  const auto file = [&](const char* name) { return (dir / name).string(); };
  ASSERT_EQ(run(hmco({"--plugin", bandit(), "run", bandit_study(), "-o", file("full.h5"), "-q"}), dir, "full").code, 0);
  for (const char* shard : {"0/2", "1/2"}) {
    const std::string out = file(shard[0] == '0' ? "s0.h5" : "s1.h5");
    ASSERT_EQ(run(hmco({"--plugin", bandit(), "run", bandit_study(), "--shard", shard, "-o", out, "-q"}), dir, out).code, 0);
  }
  const Outcome merged = run(hmco({"merge", "-o", file("merged.h5"), file("s0.h5"), file("s1.h5")}), dir, "merge");
  ASSERT_EQ(merged.code, 0) << merged.err;
  EXPECT_EQ(h5diff_datasets(file("full.h5"), file("merged.h5"), dir), "");
  const results::ResultFile f = results::read_results(file("merged.h5"));
  ASSERT_EQ(f.outputs.size(), 2u);
  for (double c : *f.output("optimum_final")) EXPECT_EQ(c, 1.5);
}

TEST_F(Plugins, ShardsMergedWithoutThePluginEqualTheUnshardedRun) {
  const fs::path dir = scratch_dir();
  const auto file = [&](const char* name) { return (dir / name).string(); };
  ASSERT_EQ(run(with(hmco({"--plugin", reach(), "run", reach_study(), "-o", file("full.h5")}), kSmallReach), dir, "full").code, 0);
  ASSERT_EQ(run(with(hmco({"run", reach_study(), "--plugin", reach(), "--shard", "0/2", "-o", file("s0.h5")}), kSmallReach),
                dir, "s0").code, 0);
  ASSERT_EQ(run(with(hmco({"run", reach_study(), "--shard", "1/2", "-o", file("s1.h5")}), kSmallReach), dir, "s1",
                {"HMCO_PLUGINS=" + reach()}).code, 0);
  const Outcome merged = run(hmco({"merge", "-o", file("merged.h5"), file("s0.h5"), file("s1.h5")}), dir, "merge");
  ASSERT_EQ(merged.code, 0) << merged.err;
  EXPECT_EQ(compare_results(file("full.h5"), file("merged.h5")), "");
  EXPECT_EQ(h5diff_datasets(file("full.h5"), file("merged.h5"), dir), "");
  // With the plugin loaded the merge takes the registered path: the same file.
  ASSERT_EQ(run(hmco({"--plugin", reach(), "merge", "-o", file("merged2.h5"), file("s0.h5"), file("s1.h5")}), dir, "m2").code, 0);
  EXPECT_EQ(h5diff_datasets(file("merged.h5"), file("merged2.h5"), dir), "");
  const Outcome summary = run(hmco({"summarize", file("merged.h5")}), dir, "summary");
  EXPECT_EQ(summary.code, 0) << summary.err;
  EXPECT_THAT(summary.out, HasSubstr("12/12 runs finished"));
}

TEST_F(Plugins, AFailedRunResumesWithThePrintedCommandToTheUninterruptedFile) {
  const fs::path dir = scratch_dir();
  const std::string out = (dir / "o.h5").string(), ref = (dir / "ref.h5").string();
  ASSERT_EQ(run(with(hmco({"--plugin", reach(), "run", reach_study(), "-o", ref}), kSmallReach), dir, "ref").code, 0);
  const Outcome failed = run(with(hmco({"--plugin", reach(), "run", reach_study(), "-o", out, "--checkpoint-runs", "1"}),
                                  kSmallReach),
                             dir, "failed", {"HMCO_TEST_FAULT=journal_append:5"});
  ASSERT_TRUE(exited_cleanly(failed));
  ASSERT_EQ(failed.code, 1) << failed.err;
  const std::string resume = printed_resume_command(failed.err);
  EXPECT_THAT(resume, HasSubstr("--plugin " + reach() + " run "));
  EXPECT_THAT(resume, HasSubstr(" --resume"));
  EXPECT_EQ(journal_runs(journal_of(out)), 4);
  // The journal names no parameters or axes: its snapshot needs the plugin (the finished file does not).
  const Outcome snapshot = run(hmco({"--plugin", reach(), "summarize", journal_of(out).string()}), dir, "snapshot");
  EXPECT_EQ(snapshot.code, 0) << snapshot.err;
  EXPECT_THAT(snapshot.out, HasSubstr("unfinished: 4 of 12 runs in the journal"));
  const Outcome bare = run(hmco({"summarize", journal_of(out).string()}), dir, "bare");
  EXPECT_EQ(bare.code, 2);
  EXPECT_THAT(bare.err, HasSubstr("--plugin PATH or HMCO_PLUGINS"));
  const Outcome without = run(hmco({"run", reach_study(), "-o", out, "--resume", "-q"}), dir, "without");
  EXPECT_EQ(without.code, 2);
  EXPECT_THAT(without.err, HasSubstr("--plugin PATH or HMCO_PLUGINS"));
  const Outcome resumed = run_shell(resume + " -q", dir, "resumed");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(compare_results(ref, out), "");
  EXPECT_FALSE(fs::exists(journal_of(out)));
}

TEST_F(Plugins, TheSameFileForAnyThreadsLanesAndInstructionSetLevel) {
  const fs::path dir = scratch_dir();
  const std::string ref = (dir / "ref.h5").string();
  ASSERT_EQ(run(with(hmco({"--plugin", reach(), "run", reach_study(), "-o", ref, "--threads", "1", "--lanes", "1"}),
                     kSmallReach),
                dir, "ref").code, 0);
  int i = 0;
  for (const auto& [engine, env] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--threads", "2", "--lanes", "64"}, ""},
           {{"--threads", "2", "--lanes", "5"}, "HMCO_ISA=baseline"},
           {{"--threads", "2"}, "HMCO_ISA=avx2"},
           {{"--threads", "2"}, "HMCO_ISA=avx512"}}) {
    if (env == "HMCO_ISA=avx2" && !isa_supported(Isa::kAvx2)) continue;
    if (env == "HMCO_ISA=avx512" && !isa_supported(Isa::kAvx512)) continue;
    std::string name = "o";  // appended, not "o" + …: GCC 12 raises a false -Wrestrict on the latter
    name += std::to_string(i++);
    const std::string out = (dir / (name + ".h5")).string();
    const Outcome o = run(with(with(hmco({"--plugin", reach(), "run", reach_study(), "-o", out}), engine), kSmallReach), dir,
                          "run", env.empty() ? std::vector<std::string>{} : std::vector<std::string>{env});
    ASSERT_EQ(o.code, 0) << o.err;
    EXPECT_EQ(compare_results(ref, out), "") << env;
  }
}

}  // namespace
}  // namespace hmco::reliability
