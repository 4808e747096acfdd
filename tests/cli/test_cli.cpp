// The hmco program end to end: exit codes, bad configs, thread/lane invariance of the file.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_process.hpp"

namespace hmco {
namespace {

using testing::preset;
using testing::run_hmco;
namespace fs = std::filesystem;

std::string run_hmco_shell(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while (pipe && (n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  if (pipe) pclose(pipe);
  return out;
}

// A quick joystick study: 2 cells × 6 replicates, short loops.
std::string small_study(const fs::path& dir) {
  const fs::path path = dir / "small.toml";
  std::ofstream(path) << R"([study]
name = "small"
replicates = 6
seed = 3
[scenario]
kind = "joystick"
twist_deg = 40
[learning]
n_min = 5
n_max = 15
max_updates = 12
[sweep]
"scenario.start" = ["fixed", "random"]
)";
  return path.string();
}

// Every dataset of `a` equals the one in `b` (root attributes may differ); returns how many.
int expect_same_datasets(const fs::path& a, const fs::path& b) {
  const auto listing = run_hmco_shell("h5ls " + a.string() + " | awk '{print $1}'");
  int compared = 0;
  for (std::size_t start = 0, end; (end = listing.find('\n', start)) != std::string::npos; start = end + 1) {
    const std::string object = listing.substr(start, end - start);
    const std::string cmd = "h5diff " + a.string() + " " + b.string() + " /" + object + " > /dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << object << " differs in " << b;
    ++compared;
  }
  return compared;
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "run ", "plan ", "presets ", "simulate ", "summarize ", "sensitivity ", "merge ", "keys "}) {
    const auto r = run_hmco(std::string(sub) + "--help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub;
  }
  EXPECT_EQ(run_hmco("").exit_code, 2);
  EXPECT_EQ(run_hmco("frobnicate").exit_code, 2);
}

TEST(Cli, PresetsAllLoad) {
  const auto r = run_hmco("presets");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("thesis/joystick_beta10.toml"), std::string::npos);
  EXPECT_NE(r.output.find("thesis/seesaw_duo.toml"), std::string::npos);
  EXPECT_NE(r.output.find("sweeps/twist_sweep.toml"), std::string::npos);
  EXPECT_NE(r.output.find("beyond/twist_change.toml"), std::string::npos);
  EXPECT_EQ(r.output.find("INVALID"), std::string::npos) << r.output;
}

TEST(Cli, PlanShowsTheGrid) {
  const auto r = run_hmco("plan " + preset("thesis/joystick_beta10.toml") + " --set study.replicates=7");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("runs: 14"), std::string::npos) << r.output;
}

TEST(Cli, ThreadAndLaneCountsGiveIdenticalDatasets) {
  const fs::path dir = testing::scratch_dir("threads");
  const std::string study = small_study(dir);
  const auto a = run_hmco("run " + study + " -q --threads 1 -o " + (dir / "a.h5").string());
  const auto b = run_hmco("run " + study + " -q --threads 2 --lanes 5 -o " + (dir / "b.h5").string());
  const auto c = run_hmco("run " + study + " -q --lanes 333 -o " + (dir / "c.h5").string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  ASSERT_EQ(c.exit_code, 0) << c.output;
  // Every dataset (with its attributes) must be identical; only root attributes (threads, lanes,
  // wall time, command line) may differ, so h5diff runs object by object.
  for (const char* other : {"b.h5", "c.h5"}) EXPECT_GE(expect_same_datasets(dir / "a.h5", dir / other), 15);
  const auto seed = run_hmco("run " + study + " -q --seed 4 -o " + (dir / "d.h5").string());
  ASSERT_EQ(seed.exit_code, 0);
  const std::string diff = "h5diff " + (dir / "a.h5").string() + " " + (dir / "d.h5").string() + " theta > /dev/null";
  EXPECT_NE(std::system(diff.c_str()), 0) << "another seed must change θ";
}

TEST(Cli, ShardsMergeIntoTheUnshardedFile) {
  const fs::path dir = testing::scratch_dir("shards");
  const std::string study = small_study(dir);
  ASSERT_EQ(run_hmco("run " + study + " -q -o " + (dir / "all.h5").string()).exit_code, 0);
  std::string shards;
  for (int i = 0; i < 3; ++i) {
    const std::string out = (dir / ("part" + std::to_string(i) + ".h5")).string();
    const auto r = run_hmco("run " + study + " -q --threads 1 --shard " + std::to_string(i) + "/3 -o " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    shards += " " + out;
  }
  const auto merged = run_hmco("merge -o " + (dir / "merged.h5").string() + shards);
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_GE(expect_same_datasets(dir / "all.h5", dir / "merged.h5"), 15);
  // A missing shard is named, and nothing claims to be the merged file.
  const auto missing = run_hmco("merge -o " + (dir / "m2.h5").string() + " " + (dir / "part0.h5").string());
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.output.find("runs missing"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(dir / "m2.h5"));
  const auto twice = run_hmco("merge -o " + (dir / "m3.h5").string() + " " + (dir / "part0.h5").string() + " " +
                              (dir / "part0.h5").string());
  EXPECT_NE(twice.output.find("two shards"), std::string::npos) << twice.output;
  EXPECT_EQ(run_hmco("run " + study + " -q --shard 3/3 -o " + (dir / "x.h5").string()).exit_code, 2);
  EXPECT_EQ(run_hmco("run " + study + " -q --shard 1 -o " + (dir / "x.h5").string()).exit_code, 2);
}

TEST(Cli, RefusesToOverwrite) {
  const fs::path dir = testing::scratch_dir("overwrite");
  const std::string study = small_study(dir);
  const std::string out = (dir / "o.h5").string();
  ASSERT_EQ(run_hmco("run " + study + " -q -o " + out).exit_code, 0);
  const auto again = run_hmco("run " + study + " -q -o " + out);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("--overwrite"), std::string::npos);
  EXPECT_EQ(run_hmco("run " + study + " -q --overwrite -o " + out).exit_code, 0);
}

struct BadCase {
  const char* override_text;
  const char* key;
};

TEST(Cli, BadConfigsExitTwoNamingTheKeyAndLeaveNoFile) {
  const BadCase cases[] = {
      {"learning.gamma=1.0", "learning.gamma"},
      {"learning.gamma=nan", "learning.gamma"},
      {"agents.machine.sigma=0", "agents.machine.sigma"},
      {"scenario.horizon=0", "scenario.horizon"},
      {"learning.n_min=500", "learning.n_min"},
      {"scenario.start=sideways", "scenario.start"},
      {"learning.update=adam", "learning.update"},
      {"study.replicates=0", "study.replicates"},
      {"scenario.screen=-1", "scenario.screen"},
      {"learning.bogus=1", "learning.bogus"},
      {"agents.robot.sigma=1", "agents.robot"},
      {"scenario.twist_deg=\"ten\"", "scenario.twist_deg"},
      {"sweep.\"scenario.twist_deg\"=[]", "scenario.twist_deg"},
      {"sweep.\"agents.machine.policy\"=[\"rbf\"]", "agents.machine.policy"},
      {"scenario.human_kp=3", "scenario.human_kp"},
      {"learning.alpha0=0", "learning.alpha0"},
      {"learning.max_updates=2.5", "learning.max_updates"},
      {"study.streams=twisted", "study.streams"},
  };
  const fs::path dir = testing::scratch_dir("badconfig");
  const std::string study = small_study(dir);
  for (const BadCase& c : cases) {
    const std::string out = (dir / "bad.h5").string();
    const auto r = run_hmco("run " + study + " -q -o " + out + " --set '" + c.override_text + "'");
    EXPECT_EQ(r.exit_code, 2) << c.override_text << ": " << r.output;
    EXPECT_NE(r.output.find(c.key), std::string::npos) << c.override_text << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.override_text;
    EXPECT_FALSE(fs::exists(out + ".partial")) << c.override_text;
  }
  const auto syntax = run_hmco("run " + study + " --set 'learning.gamma'");
  EXPECT_EQ(syntax.exit_code, 2);
  std::ofstream(dir / "broken.toml") << "[study\nname = 1\n";
  const auto broken = run_hmco("run " + (dir / "broken.toml").string());
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.output.find("broken.toml"), std::string::npos) << broken.output;
}

TEST(Cli, SimulateWritesATimeResponse) {
  const auto r = run_hmco("simulate " + preset("thesis/seesaw_human.toml") + " --param kd=6.32 --steps 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("time_s,angle_rad"), 0u);
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 5);  // header + t = 0..3
  EXPECT_EQ(run_hmco("simulate " + preset("thesis/seesaw_human.toml") + " --param kx=1").exit_code, 2);
  // A scenario whose registration declares no rollout: refused, naming it and the ones that have one.
  const auto none = run_hmco("simulate " + preset("thesis/joystick_beta10.toml"));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.output.find("hmco simulate: scenario \"joystick\" has no deterministic time response "
                             "(scenarios with one: \"seesaw\")"),
            std::string::npos)
      << none.output;
}

}  // namespace
}  // namespace hmco
