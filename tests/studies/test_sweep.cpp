// Sweep expansion: cell count and order (first axis slowest), per-cell values, axis metadata,
// run → (cell, replicate, stream) mapping for independent and paired streams.
#include <gtest/gtest.h>

#include <map>
#include <numbers>

#include "engine/scenarios/joystick/joystick_options.hpp"
#include "study_test_util.hpp"

namespace hmco::config::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const char* kTwoAxes = R"(
[study]
replicates = 3
seed = 7
[scenario]
kind = "joystick"
[[agents]]
name = "machine"
[sweep]
"scenario.twist_deg" = [10, 50, 120]
"scenario.start" = ["fixed", "random"]
)";

TEST(StudySweep, CartesianProductSortedAxesFirstSlowest) {
  const Study s = load(kTwoAxes);
  // toml++ iterates the [sweep] table sorted by key: scenario.start before scenario.twist_deg.
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].key, "scenario.start");
  EXPECT_EQ(s.axes[1].key, "scenario.twist_deg");
  ASSERT_EQ(s.cells.size(), 6u);
  const StartMode starts[] = {StartMode::kFixed, StartMode::kRandom};
  const double twists[] = {10, 50, 120};
  for (int c = 0; c < 6; ++c) {
    EXPECT_EQ(s.cell_index[c], (std::vector<int>{c / 3, c % 3})) << c;
    EXPECT_EQ(joystick_options(s.cells[c]).start, starts[c / 3]) << c;
    EXPECT_DOUBLE_EQ(joystick_options(s.cells[c]).twist_rad, twists[c % 3] * kDeg) << c;
    EXPECT_DOUBLE_EQ(joystick_options(s.cells[c]).twist_end_rad, twists[c % 3] * kDeg) << c;  // derived per cell
  }
}

TEST(StudySweep, AxisMetadata) {
  const Study s = load(kTwoAxes);
  const SweepAxis& start = s.axes[0];
  EXPECT_EQ(start.variable, "start");
  EXPECT_FALSE(start.numeric);
  EXPECT_EQ(start.labels, (std::vector<std::string>{"fixed", "random"}));
  const SweepAxis& twist = s.axes[1];
  EXPECT_EQ(twist.variable, "twist_deg");
  EXPECT_TRUE(twist.numeric);
  EXPECT_EQ(twist.numbers, (std::vector<double>{10, 50, 120}));  // degrees, as written
  EXPECT_EQ(twist.labels, (std::vector<std::string>{"10", "50", "120"}));
}

TEST(StudySweep, VariableNamesAvoidReservedAndClashingNames) {
  const Study s = load(R"(
[scenario]
kind = "seesaw"
[[agents]]
name = "machine"
[sweep]
"learning.update" = ["sga", "lm"]
"agents.machine.sigma" = [1, 3]
"agents.machine.init.kd" = [1.5]
"learning.sync" = [true, false]
"learning.alpha0" = [0.5]
)");
  std::map<std::string, std::string> var;
  for (const SweepAxis& a : s.axes) var[a.key] = a.variable;
  EXPECT_EQ(var["learning.update"], "learning_update");  // "update" is a result dimension
  EXPECT_EQ(var["agents.machine.sigma"], "machine_sigma");
  EXPECT_EQ(var["agents.machine.init.kd"], "machine_init_kd");
  EXPECT_EQ(var["learning.alpha0"], "alpha0");
  EXPECT_EQ(var["learning.sync"], "sync");
  for (const SweepAxis& a : s.axes) {
    if (a.key == "learning.sync") {
      EXPECT_FALSE(a.numeric);
      EXPECT_EQ(a.labels, (std::vector<std::string>{"true", "false"}));
    }
  }
  EXPECT_EQ(s.cells.size(), 8u);
}

TEST(StudySweep, AgentAxesSetTheNamedAgent) {
  const Study s = load(R"(
[scenario]
kind = "seesaw"
[[agents]]
name = "m1"
learns = ["kp"]
[[agents]]
name = "m2"
learns = ["kd"]
[sweep]
"agents.m2.sigma" = [1, 2]
"agents.m1.init.kd" = [0.5, 0.25]
)");
  ASSERT_EQ(s.cells.size(), 4u);
  // Axes sorted: agents.m1.init.kd (slow), agents.m2.sigma (fast).
  EXPECT_EQ(s.cells[0].agents[0].fixed_kd, 0.5);
  EXPECT_EQ(s.cells[3].agents[0].fixed_kd, 0.25);
  EXPECT_EQ(s.cells[0].agents[1].sigma, 1.0);
  EXPECT_EQ(s.cells[1].agents[1].sigma, 2.0);
  EXPECT_EQ(s.cells[1].agents[0].sigma, 1.0);  // m1 untouched
}

TEST(StudySweep, IndependentStreamsKeyByRun) {
  const Study s = load(kTwoAxes);
  EXPECT_EQ(s.replicates, 3);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.num_runs(), 18);
  const RunSpec r = s.run_spec(10);
  EXPECT_EQ(r.cell, 3);
  EXPECT_EQ(r.replicate, 1);
  EXPECT_EQ(r.stream_id, 10u);
}

TEST(StudySweep, PairedStreamsKeyByReplicate) {
  const Study s = load(kTwoAxes, {"study.streams=paired"});
  EXPECT_EQ(s.streams, Streams::kPaired);
  for (std::int64_t run = 0; run < s.num_runs(); ++run) {
    const RunSpec r = s.run_spec(run);
    EXPECT_EQ(r.cell, run / 3);
    EXPECT_EQ(r.replicate, run % 3);
    EXPECT_EQ(r.stream_id, static_cast<std::uint64_t>(run % 3));  // same noise in every cell
  }
}

TEST(StudySweep, PlanTextListsAxesCellsRunsAndSteps) {
  const Study s = load(kTwoAxes);
  const std::string plan = plan_text(s);
  EXPECT_NE(plan.find("scenario.twist_deg"), std::string::npos);
  EXPECT_NE(plan.find("cell 5: start = random, twist_deg = 120"), std::string::npos) << plan;
  EXPECT_NE(plan.find("runs: 18"), std::string::npos) << plan;
  // 18 runs × min(1e6, 100 updates × 100 episodes) × K 50.
  EXPECT_NE(plan.find("env steps: ≤ " + std::to_string(18LL * 10000 * 50)), std::string::npos) << plan;
  EXPECT_EQ(episode_bound(s.cells[0]), 10000);
}

TEST(StudySweep, CrossFieldRulesAreCheckedPerCell) {
  try {
    load("[scenario]\nkind = \"joystick\"\n[sweep]\n\"learning.n_min\" = [10, 200]\n");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("learning.n_min = 200"), std::string::npos) << what;
    EXPECT_NE(what.find("learning.n_max = 100"), std::string::npos) << what;
    EXPECT_NE(what.find("cell 1"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace hmco::config::testing
