// --set: plain keys, agent keys by name, replacing a sweep axis by one value, adding an axis.
#include <gtest/gtest.h>

#include <numbers>

#include "engine/scenarios/joystick/joystick_options.hpp"
#include "study_test_util.hpp"

namespace hmco::config::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const char* kBase = R"(
[scenario]
kind = "joystick"
[[agents]]
name = "machine"
sigma = 0.1
[sweep]
"scenario.twist_deg" = [10, 50, 120]
)";

TEST(StudyOverrides, PlainKeys) {
  const Study s = load(kBase, {"learning.gamma=0.9", "scenario.start=random", "study.replicates = 4",
                               "scenario.start_pos=[1, 2.5]", "learning.update=\"sga\""});
  for (const CellOptions& c : s.cells) {
    EXPECT_EQ(c.learning.gamma, 0.9);
    EXPECT_EQ(joystick_options(c).start, StartMode::kRandom);  // bare word taken as a string
    EXPECT_EQ(joystick_options(c).start_x, 1.0);
    EXPECT_EQ(joystick_options(c).start_y, 2.5);
    EXPECT_EQ(c.learning.update, UpdateRule::kSga);
  }
  EXPECT_EQ(s.replicates, 4);
}

TEST(StudyOverrides, LaterOverrideWins) {
  const Study s = load(kBase, {"learning.gamma=0.5", "learning.gamma=0.6"});
  EXPECT_EQ(s.cells[0].learning.gamma, 0.6);
}

TEST(StudyOverrides, AgentKeysByName) {
  const Study s = load(kBase, {"agents.machine.sigma=3", "agents.machine.init.theta_deg=45"});
  EXPECT_EQ(s.cells[0].agents[0].sigma, 3.0);
  EXPECT_DOUBLE_EQ(s.cells[0].agents[0].init[0], 45 * kDeg);
}

TEST(StudyOverrides, DefaultAgentIsAddressable) {
  const Study s = load("[scenario]\nkind = \"seesaw\"\n", {"agents.machine.init.kd=6.32", "agents.machine.bounds.kd=[1, 250]"});
  EXPECT_EQ(s.cells[0].agents[0].init, std::vector<double>{6.32});
  EXPECT_EQ(s.cells[0].agents[0].upper, std::vector<double>{250.0});
}

TEST(StudyOverrides, SetOnASweepAxisReplacesTheAxis) {
  const Study s = load(kBase, {"scenario.twist_deg=75"});
  EXPECT_TRUE(s.axes.empty());
  ASSERT_EQ(s.cells.size(), 1u);
  EXPECT_DOUBLE_EQ(joystick_options(s.cells[0]).twist_rad, 75 * kDeg);
  EXPECT_EQ(s.resolved_toml.find("[sweep]\n\"scenario.twist_deg\""), std::string::npos) << s.resolved_toml;
}

TEST(StudyOverrides, SetSweepReplacesOrAddsAnAxis) {
  const Study replaced = load(kBase, {"sweep.\"scenario.twist_deg\"=[0,90,180, 270]"});
  ASSERT_EQ(replaced.axes.size(), 1u);
  EXPECT_EQ(replaced.axes[0].numbers, (std::vector<double>{0, 90, 180, 270}));
  const Study added = load(kBase, {"sweep.\"agents.machine.sigma\"=[1, 3]"});
  ASSERT_EQ(added.axes.size(), 2u);
  EXPECT_EQ(added.axes[0].key, "agents.machine.sigma");
  EXPECT_EQ(added.cells.size(), 6u);
  EXPECT_EQ(added.cells[5].agents[0].sigma, 3.0);
}

TEST(StudyOverrides, SetCanChangeTheScenarioKind) {
  const Study s = load("[scenario]\nkind = \"joystick\"\n", {"scenario.kind=seesaw"});
  EXPECT_EQ(s.cells[0].scenario, ScenarioKind::kSeesaw);
  EXPECT_EQ(s.cells[0].learning.gamma, 0.95);  // seesaw default
}

}  // namespace
}  // namespace hmco::config::testing
