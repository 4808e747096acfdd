// Bad configs are rejected before any work with a ConfigError naming the full key path and, for
// range errors, the allowed range. One table row per mistake.
#include <gtest/gtest.h>

#include "study_test_util.hpp"

namespace hmco::config::testing {
namespace {

struct BadConfig {
  const char* name;
  std::string toml;
  std::vector<std::string> sets;
  std::vector<std::string> must_contain;  // substrings of what()
};

void PrintTo(const BadConfig& bad, std::ostream* os) { *os << bad.name; }

const std::string kJoy = "[scenario]\nkind = \"joystick\"\n";
const std::string kSee = "[scenario]\nkind = \"seesaw\"\n";

std::vector<BadConfig> bad_configs() {
  return {
      {"unknown_top_level_key", kJoy + "[learnin]\ngamma = 0.9\n", {}, {"learnin", "not a known key"}},
      {"unknown_learning_key", kJoy + "[learning]\ngama = 0.9\n", {}, {"learning.gama", "allowed keys", "gamma"}},
      {"unknown_agent_key", kJoy + "[[agents]]\nname = \"machine\"\nsgima = 1\n", {}, {"agents.machine.sgima"}},
      {"unknown_inline_table_key", kJoy + "[[agents]]\ninit = { theta = 1 }\n", {}, {"agents.machine.init.theta"}},
      {"typo_scenario_kind", "[scenario]\nkind = \"joystik\"\n", {}, {"scenario.kind", "\"joystick\", \"seesaw\""}},
      {"missing_scenario_kind", "[learning]\ngamma = 0.5\n", {}, {"scenario.kind", "required"}},
      {"gamma_one", kJoy + "[learning]\ngamma = 1\n", {}, {"learning.gamma = 1", "out of range", "allowed [0, 1)"}},
      {"gamma_nan", kJoy + "[learning]\ngamma = nan\n", {}, {"learning.gamma = nan", "finite", "[0, 1)"}},
      {"gamma_inf", kJoy + "[learning]\ngamma = inf\n", {}, {"learning.gamma", "finite"}},
      {"sigma_zero", kJoy + "[[agents]]\nsigma = 0\n", {}, {"agents.machine.sigma = 0", "(0, 1e6]"}},
      {"sigma_negative", kJoy + "[[agents]]\nsigma = -1\n", {}, {"agents.machine.sigma = -1", "(0, 1e6]"}},
      {"horizon_zero", kJoy + "horizon = 0\n", {}, {"scenario.horizon = 0", "[1, 1e6]"}},
      {"horizon_fraction", kJoy + "horizon = 2.5\n", {}, {"scenario.horizon = 2.5", "expected integer"}},
      {"int_key_given_float", kJoy + "horizon = 10.0\n", {}, {"scenario.horizon = 10.0", "expected integer"}},
      {"n_min_above_n_max", kJoy + "[learning]\nn_min = 50\nn_max = 20\n", {},
       {"learning.n_min = 50", "learning.n_max = 20"}},
      {"empty_sweep_axis", kJoy + "[sweep]\n\"scenario.twist_deg\" = []\n", {}, {"scenario.twist_deg", "empty"}},
      {"sweep_unknown_key", kJoy + "[sweep]\n\"scenario.twist\" = [1]\n", {}, {"scenario.twist", "not a known key"}},
      {"sweep_agent_policy", kJoy + "[sweep]\n\"agents.machine.policy\" = [\"rbf\"]\n", {},
       {"agents.machine.policy", "cannot be swept"}},
      {"sweep_study_key", kJoy + "[sweep]\n\"study.seed\" = [1, 2]\n", {}, {"study.seed", "cannot be swept"}},
      {"sweep_unknown_agent", kJoy + "[sweep]\n\"agents.robot.sigma\" = [1]\n", {}, {"agents.robot.sigma", "robot"}},
      {"sweep_value_out_of_range", kJoy + "[sweep]\n\"learning.gamma\" = [0.5, 1.5]\n", {},
       {"learning.gamma = 1.5", "allowed [0, 1)"}},
      {"sweep_not_array", kJoy + "[sweep]\n\"learning.gamma\" = 0.5\n", {}, {"learning.gamma", "array"}},
      {"set_without_equals", kJoy, {"learning.gamma"}, {"learning.gamma", "key=value"}},
      {"set_unknown_key", kJoy, {"learning.gama=0.9"}, {"learning.gama", "unknown key"}},
      {"set_bad_value", kJoy, {"learning.gamma=[0.9"}, {"learning.gamma", "not valid TOML"}},
      {"set_out_of_range", kJoy, {"learning.gamma=2"}, {"learning.gamma = 2", "[0, 1)"}},
      {"set_unknown_agent", kJoy, {"agents.robot.sigma=2"}, {"agents.robot.sigma", "no agent named"}},
      {"set_malformed_key", kJoy, {"learning..gamma=0.5"}, {"learning..gamma", "malformed key"}},
      {"duplicate_agent_names", kSee + "[[agents]]\nname = \"m\"\nlearns = [\"kp\"]\n[[agents]]\nname = \"m\"\n", {},
       {"agents.m.name", "duplicate"}},
      {"bad_agent_name", kJoy + "[[agents]]\nname = \"1st\"\n", {}, {"agents[0].name", "[A-Za-z_]"}},
      {"bounds_lo_above_hi", kJoy + "[[agents]]\nbounds = { theta_deg = [10, -10] }\n", {},
       {"agents.machine.bounds.theta_deg", "lo > hi"}},
      {"init_outside_bounds", kJoy + "[[agents]]\ninit = { theta_deg = 20 }\nbounds = { theta_deg = [-10, 10] }\n", {},
       {"agents.machine.init.theta_deg = 20", "agents.machine.bounds.theta_deg"}},
      {"seesaw_learns_ki", kSee + "[[agents]]\nlearns = [\"ki\"]\n", {}, {"agents.machine.learns", "\"ki\"", "\"kp\", \"kd\""}},
      {"seesaw_learns_empty", kSee + "[[agents]]\nlearns = []\n", {}, {"agents.machine.learns", "empty"}},
      {"overlapping_learns", kSee + "[[agents]]\nname = \"m1\"\nlearns = [\"kp\", \"kd\"]\n[[agents]]\nname = \"m2\"\nlearns = [\"kd\"]\n",
       {}, {"agents.m2.learns", "agents.m1", "overlapping"}},
      {"seesaw_bounds_on_fixed_gain", kSee + "[[agents]]\nlearns = [\"kd\"]\nbounds = { kp = [0, 1] }\n", {},
       {"agents.machine.bounds.kp", "only for learned gains"}},
      {"seesaw_start_continue", kSee + "start = \"continue\"\n", {}, {"scenario.start = \"continue\"", "\"random\", \"fixed\""}},
      {"rbf_grid_zero", kJoy + "[[agents]]\npolicy = \"rbf\"\nrbf_grid = 0\n", {}, {"agents.machine.rbf_grid = 0", "[1, 64]"}},
      {"rbf_grid_above_64", kJoy + "[[agents]]\npolicy = \"rbf\"\nrbf_grid = 65\n", {}, {"agents.machine.rbf_grid = 65", "[1, 64]"}},
      {"rbf_grid_without_rbf", kJoy + "[[agents]]\nrbf_grid = 4\n", {}, {"agents.machine.rbf_grid", "rbf"}},
      {"rbf_features_without_rbf", kJoy + "[[agents]]\nrbf_features = \"recurrence\"\n", {},
       {"agents.machine.rbf_features", "rbf"}},
      {"rbf_features_unknown", kJoy + "[[agents]]\npolicy = \"rbf\"\nrbf_features = \"fast\"\n", {},
       {"agents.machine.rbf_features", "exact", "recurrence"}},
      {"twist_as_string", kJoy + "twist_deg = \"ten\"\n", {}, {"scenario.twist_deg", "expected float", "[-3600, 3600]"}},
      {"toml_syntax_error", kJoy + "horizon = [1,\n", {}, {"test.toml:", "syntax error"}},
      {"streams_bogus", kJoy + "[study]\nstreams = \"bogus\"\n", {}, {"study.streams = \"bogus\"", "\"independent\", \"paired\""}},
      {"replicates_zero", kJoy + "[study]\nreplicates = 0\n", {}, {"study.replicates = 0", "[1, 1e7]"}},
      {"seed_negative", kJoy + "[study]\nseed = -1\n", {}, {"study.seed = -1", "[0, 2^63-1]"}},
      {"joystick_key_in_seesaw", kSee + "screen = 70\n", {}, {"scenario.screen", "joystick key", "seesaw"}},
      {"seesaw_key_in_joystick", kJoy + "inertia = 2\n", {}, {"scenario.inertia", "seesaw key", "joystick"}},
      {"seesaw_agent_key_in_joystick", kJoy + "[[agents]]\nlearns = [\"kd\"]\n", {}, {"agents.machine.learns", "seesaw key"}},
      {"start_pos_outside_screen", kJoy + "start_pos = [80, 10]\n", {}, {"scenario.start_pos", "scenario.screen = 70"}},
      {"sigma_min_above_sigma", kJoy + "[[agents]]\nsigma = 0.1\nsigma_min = 0.2\n", {},
       {"agents.machine.sigma_min = 0.2", "agents.machine.sigma = 0.1"}},
      {"natural_too_many_params", kJoy + "[learning]\nupdate = \"natural\"\n[[agents]]\npolicy = \"rbf\"\nrbf_grid = 17\n", {},
       {"learning.update", "256"}},
      {"too_many_params",
       kJoy + "[[agents]]\nname = \"a\"\npolicy = \"rbf\"\nrbf_grid = 32\n[[agents]]\nname = \"b\"\npolicy = \"rbf\"\n"
              "rbf_grid = 32\n[[agents]]\nname = \"c\"\npolicy = \"rbf\"\nrbf_grid = 32\n[[agents]]\nname = \"d\"\n"
              "policy = \"rbf\"\nrbf_grid = 32\n[[agents]]\nname = \"e\"\n",
       {}, {"agents", "4097", "4096"}},
      {"section_not_table", "scenario = 3\n", {}, {"scenario", "must be a table"}},
      {"agents_single_table", kJoy + "[agents]\nname = \"m\"\n", {}, {"agents", "[[agents]]"}},
      {"bool_given_string", kJoy + "[learning]\nsync = \"yes\"\n", {}, {"learning.sync", "expected boolean"}},
      {"human_noise_deg_180", kJoy + "human_noise_deg = 180\n", {}, {"scenario.human_noise_deg = 180", "[0, 180)"}},
      {"dt_zero", kJoy + "dt = 0\n", {}, {"scenario.dt = 0", "(0, 1]"}},
      {"init_table_as_value", kJoy + "[[agents]]\ninit = 3\n", {}, {"agents.machine.init", "must be a table"}},
      // The joystick's adapting human (engine/MODEL.md §6.4): its modes and every key's range.
      {"joystick_human_seesaw_mode", kJoy + "[human]\nadapt = \"error_effort\"\n", {},
       {"human.adapt", "\"none\", \"one_state\", \"two_state\""}},
      {"seesaw_human_joystick_mode", kSee + "[human]\nadapt = \"two_state\"\n", {}, {"human.adapt", "\"error_effort\""}},
      {"joystick_human_rate_fast", kJoy + "[human]\nadapt = \"two_state\"\nrate_fast = 1.5\n", {},
       {"human.rate_fast = 1.5", "[0, 1]"}},
      {"joystick_human_retention_slow", kJoy + "[human]\nadapt = \"one_state\"\nretention_slow = -0.1\n", {},
       {"human.retention_slow = -0.1", "[0, 1]"}},
      {"joystick_human_x0", kJoy + "[human]\nadapt = \"two_state\"\nx0_deg = 4000\n", {},
       {"human.x0_deg = 4000", "[-3600, 3600]"}},
      {"joystick_human_key_in_seesaw", kSee + "[human]\nadapt = \"error_effort\"\nrate_slow = 0.1\n", {},
       {"human.rate_slow", "joystick key"}},
  };
}

class StudyErrors : public ::testing::TestWithParam<BadConfig> {};

TEST_P(StudyErrors, RejectedWithKeyPathAndAllowedValues) {
  const BadConfig& bad = GetParam();
  try {
    load(bad.toml, bad.sets);
    FAIL() << bad.name << ": expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("config: ", 0), 0u) << what;
    for (const std::string& part : bad.must_contain) EXPECT_NE(what.find(part), std::string::npos) << "missing '" << part << "' in: " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, StudyErrors, ::testing::ValuesIn(bad_configs()),
                         [](const ::testing::TestParamInfo<BadConfig>& info) { return std::string(info.param.name); });

TEST(StudyErrorsTable, HasAtLeastTwentyRows) { EXPECT_GE(bad_configs().size(), 20u); }

TEST(StudyErrorsMessage, ExactRangeMessage) {
  try {
    load(kJoy + "[learning]\ngamma = 1.5\n");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "config: learning.gamma = 1.5 is out of range: allowed [0, 1)");
    EXPECT_EQ(e.key(), "learning.gamma");
  }
}

TEST(StudyErrorsMessage, SyntaxErrorHasLineAndColumn) {
  try {
    load("[scenario]\nkind = \"joystick\"\nhorizon = = 3\n");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.toml:3:"), std::string::npos) << e.what();
  }
}

TEST(StudyErrorsMessage, MissingFile) {
  EXPECT_THROW(load_study_file("/nonexistent/study.toml", {}), ConfigError);
}

}  // namespace
}  // namespace hmco::config::testing
