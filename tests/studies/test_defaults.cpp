// The defaults a study file gets beyond the initialisers: the parameter layout, the derived
// defaults, the thesis' values; degrees become radians.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "engine/policy/rbf_field.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"
#include "study_test_util.hpp"

namespace hmco::config::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// That every key's default is its member's initialiser is tests/studies/test_option_fields.cpp's;
// here: the parameter layout a study without [[agents]] gets, and the study-level defaults.
TEST(StudyDefaults, JoystickMinimalHasOneRotationAgent) {
  const Study s = load(kJoystickMinimal);
  EXPECT_EQ(s.name, "test");  // stem of the source name
  EXPECT_TRUE(s.axes.empty());
  ASSERT_EQ(s.cells.size(), 1u);
  ASSERT_EQ(s.cell_index.size(), 1u);
  const CellOptions& c = s.cells[0];
  EXPECT_EQ(c.scenario, ScenarioKind::kJoystick);
  EXPECT_EQ(joystick_options(c).start_x, joystick_options(c).screen / 2);  // the derived default: the centre
  EXPECT_EQ(joystick_options(c).start_y, joystick_options(c).screen / 2);
  EXPECT_EQ(joystick_options(c).twist_end_rad, joystick_options(c).twist_rad);
  ASSERT_EQ(c.agents.size(), 1u);
  const AgentOptions& a = c.agents[0];
  EXPECT_EQ(a.name, "machine");
  EXPECT_EQ(a.policy, PolicyFamily::kRotation);
  EXPECT_EQ(a.sigma_min, std::min(AgentOptions{}.sigma_min, a.sigma));
  EXPECT_EQ(a.init, std::vector<double>{0.0});
  EXPECT_EQ(a.lower, std::vector<double>{-INFINITY});
  EXPECT_EQ(a.upper, std::vector<double>{INFINITY});
  EXPECT_EQ(a.param_names, std::vector<std::string>{"theta"});
  EXPECT_EQ(a.param_units, std::vector<std::string>{"rad"});
  EXPECT_EQ(s.param_names(), std::vector<std::string>{"machine.theta"});
}

// The thesis' values are the defaults where it gives them (README "Study config"): a model
// contract, stated here from the thesis, not from the structs.
TEST(StudyDefaults, ThesisValuesAreTheDefaults) {
  const CellOptions joystick = load(kJoystickMinimal).cells[0];  // thesis §5.1.2
  EXPECT_EQ(joystick_options(joystick).screen, 70.0);
  EXPECT_EQ(joystick.learning.dt, 1.0 / 60.0);
  EXPECT_EQ(joystick.learning.gamma, 0.85);
  EXPECT_EQ(joystick.learning.alpha0, 0.9);
  EXPECT_EQ(joystick.learning.alpha_schedule, AlphaSchedule::kHarmonic);
  EXPECT_EQ(joystick.agents[0].sigma, 0.1);
  const CellOptions seesaw = load(kSeesawMinimal).cells[0];  // thesis §5.2.2
  EXPECT_EQ(seesaw_options(seesaw).inertia, 1.0);
  EXPECT_EQ(seesaw_options(seesaw).human_kp, 10.0);
  EXPECT_EQ(seesaw_options(seesaw).human_kd, 0.0);
  EXPECT_EQ(seesaw.learning.gamma, 0.95);
}

TEST(StudyDefaults, JoystickDegreesBecomeRadiansAndDerivedDefaultsFollow) {
  const Study s = load(R"(
[scenario]
kind = "joystick"
screen = 40
twist_deg = 50
human_noise_deg = 10
[[agents]]
name = "m"
sigma = 0.0005
init = { theta_deg = 30 }
bounds = { theta_deg = [-90, 90.5] }
)");
  const CellOptions& c = s.cells[0];
  EXPECT_DOUBLE_EQ(joystick_options(c).twist_rad, 50 * kDeg);
  EXPECT_DOUBLE_EQ(joystick_options(c).twist_end_rad, 50 * kDeg);  // twist_deg_end defaults to twist_deg
  EXPECT_DOUBLE_EQ(joystick_options(c).human_noise_rad, 10 * kDeg);
  EXPECT_EQ(joystick_options(c).start_x, 20.0);  // centre of a 40 screen
  EXPECT_EQ(joystick_options(c).start_y, 20.0);
  const AgentOptions& a = c.agents[0];
  EXPECT_EQ(a.sigma_min, 0.0005);  // min(1e-3, sigma)
  EXPECT_DOUBLE_EQ(a.init[0], 30 * kDeg);
  EXPECT_DOUBLE_EQ(a.lower[0], -90 * kDeg);
  EXPECT_DOUBLE_EQ(a.upper[0], 90.5 * kDeg);
}

TEST(StudyDefaults, RbfAgentHasGridSquaredParameters) {
  const Study s = load(R"(
[scenario]
kind = "joystick"
[[agents]]
name = "machine"
policy = "rbf"
rbf_grid = 3
init = { theta_deg = 10 }
)");
  const AgentOptions& a = s.cells[0].agents[0];
  EXPECT_EQ(a.policy, PolicyFamily::kRbf);
  EXPECT_EQ(a.rbf_grid, 3);
  ASSERT_EQ(a.init.size(), 9u);
  for (double x : a.init) EXPECT_DOUBLE_EQ(x, 10 * kDeg);
  EXPECT_EQ(a.param_names.front(), "w0");
  EXPECT_EQ(a.param_names.back(), "w8");
  EXPECT_EQ(s.num_params(), 9);
  EXPECT_EQ(a.rbf_features, RbfFeatures::kExact);  // one exponential per centre unless asked
}

// The largest grid is accepted (H = kRbfMaxWindow², the range agents.*.rbf_grid declares), with
// compact support and the recurrence features.
TEST(StudyDefaults, RbfGridReachesItsLargestValue) {
  const Study s = load("[scenario]\nkind = \"joystick\"\n[[agents]]\nname = \"machine\"\npolicy = \"rbf\"\nrbf_grid = " +
                       std::to_string(kRbfMaxWindow) + "\nrbf_support = 3\nrbf_features = \"recurrence\"\n");
  const AgentOptions& a = s.cells[0].agents[0];
  EXPECT_EQ(a.rbf_grid, kRbfMaxWindow);
  EXPECT_EQ(a.rbf_features, RbfFeatures::kRecurrence);
  EXPECT_EQ(s.num_params(), kRbfMaxWindow * kRbfMaxWindow);
  EXPECT_EQ(s.num_params(), 4096);
}

TEST(StudyDefaults, SeesawMinimalLearnsKdFromOne) {
  const Study s = load(kSeesawMinimal);
  const CellOptions& c = s.cells[0];
  EXPECT_EQ(c.scenario, ScenarioKind::kSeesaw);
  ASSERT_EQ(c.agents.size(), 1u);
  const AgentOptions& a = c.agents[0];
  EXPECT_EQ(a.name, "machine");
  EXPECT_EQ(a.policy, PolicyFamily::kGains);
  EXPECT_EQ(a.learns, std::vector<int>{1});
  EXPECT_EQ(a.init, std::vector<double>{1.0});  // k_dm = 1
  EXPECT_EQ(a.fixed_kp, 0.0);
  EXPECT_EQ(a.param_names, std::vector<std::string>{"kd"});
  EXPECT_EQ(a.param_units, std::vector<std::string>{"N m s/rad"});
}

TEST(StudyDefaults, SeesawTwoLearnersSplitGains) {
  const Study s = load(R"(
[scenario]
kind = "seesaw"
human_kp = 0
[[agents]]
name = "m1"
learns = ["kp"]
sigma = 1
init = { kp = 5, kd = 2 }
bounds = { kp = [1, 250] }
[[agents]]
name = "m2"
learns = ["kd"]
exploration = "gain"
sigma = 2
bounds = { kd = [1, 250] }
)");
  const CellOptions& c = s.cells[0];
  ASSERT_EQ(c.agents.size(), 2u);
  const AgentOptions& m1 = c.agents[0];
  EXPECT_EQ(m1.learns, std::vector<int>{0});
  EXPECT_EQ(m1.init, std::vector<double>{5.0});
  EXPECT_EQ(m1.fixed_kd, 2.0);
  EXPECT_EQ(m1.lower, std::vector<double>{1.0});
  EXPECT_EQ(m1.upper, std::vector<double>{250.0});
  EXPECT_EQ(m1.param_units, std::vector<std::string>{"N m/rad"});
  const AgentOptions& m2 = c.agents[1];
  EXPECT_EQ(m2.exploration, Exploration::kGain);
  EXPECT_EQ(m2.init, std::vector<double>{1.0});
  EXPECT_EQ(m2.fixed_kp, 0.0);
  EXPECT_EQ(s.param_names(), (std::vector<std::string>{"m1.kp", "m2.kd"}));
  EXPECT_EQ(s.agent_names(), (std::vector<std::string>{"m1", "m2"}));
}

TEST(StudyDefaults, SeesawLearnsBothGainsInOrderKpKd) {
  const Study s = load(R"(
[scenario]
kind = "seesaw"
[[agents]]
learns = ["kd", "kp"]
init = { kp = 3, kd = 4 }
)");
  const AgentOptions& a = s.cells[0].agents[0];
  EXPECT_EQ(a.learns, (std::vector<int>{0, 1}));
  EXPECT_EQ(a.init, (std::vector<double>{3.0, 4.0}));
  EXPECT_EQ(a.param_names, (std::vector<std::string>{"kp", "kd"}));
}

TEST(StudyDefaults, IntegersAreAcceptedForFloatKeys) {
  const Study s = load("[scenario]\nkind = \"joystick\"\ndt = 1\n[learning]\nalpha0 = 2\n");
  EXPECT_EQ(s.cells[0].learning.dt, 1.0);
  EXPECT_EQ(s.cells[0].learning.alpha0, 2.0);
}

TEST(StudyDefaults, DescribeKeysListsEveryKey) {
  const std::string md = describe_keys();
  EXPECT_NE(md.find("| key | type | unit | default | allowed | meaning |"), std::string::npos);
  for (const char* key : {"`learning.gamma`", "`scenario.twist_deg`", "`agents.<name>.sigma`",
                          "`agents.<name>.init.kd`", "`record.episodes`", "`study.streams`"})
    EXPECT_NE(md.find(key), std::string::npos) << key;
  EXPECT_NE(md.find("[0, 1)"), std::string::npos);
}

}  // namespace
}  // namespace hmco::config::testing
