// The Gaussian bandit (gaussian_bandit.hpp), a scenario registered from tests/ only, runs end to end:
// from a TOML string through the config loader, through the engine under TBB, to learning that
// converges on its known optimum, with bit-identical runs for any thread and lane count.
#include <gtest/gtest.h>

#include <cmath>

#include "studies/config/config_error.hpp"
#include "studies/config/key_schema.hpp"
#include "studies/config/study_loader.hpp"
#include "tests/engine/mean_se.hpp"
#include "tests/engine/record_compare.hpp"
#include "tests/scenarios/gaussian_bandit.hpp"
#include "tests/studies/option_field_checks.hpp"

namespace hmco::testing {
namespace {

constexpr double kOptimum = 1.5;

// Constant-step gradient ascent on J(θ) = −((θ − c)² + Σ): θ ← θ + α·ĝ halves the distance to c
// per update in expectation (α = 0.25, ∇J = −2(θ − c)).
const std::string kStudy = R"(
[study]
name = "bandit"
replicates = 48
seed = 11

[scenario]
kind = "bandit"
optimum = 1.5

[[agents]]
name = "machine"
sigma = 0.25
init = { action = -1.0 }

[learning]
update = "sga"
alpha_schedule = "constant"
alpha0 = 0.25
n_min = 20
n_max = 200
max_updates = 40
)";

Study load(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return config::load_study_text(text, overrides, "bandit.toml");
}

std::string config_error(const std::string& text) {
  try {
    load(text);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(GaussianBandit, RegistersAsAThirdKind) {
  EXPECT_EQ(static_cast<int>(kBandit), 2);  // after the built-in joystick and seesaw
  EXPECT_STREQ(config::kind_name(kBandit), "bandit");
  ScenarioKind parsed{};
  ASSERT_TRUE(parse("bandit", &parsed));
  EXPECT_EQ(parsed, kBandit);
  const std::string keys = config::describe_keys();
  EXPECT_NE(keys.find("| `scenario.optimum` | float | m | `0.0` | [-1000, 1000] | (bandit) c, the best action"),
            std::string::npos);
  EXPECT_NE(keys.find("`joystick 50, seesaw 120, bandit 1`"), std::string::npos) << "its horizon default";
  EXPECT_NE(keys.find("\"joystick\", \"seesaw\", \"bandit\""), std::string::npos) << "scenario.kind's choices";
}

// Its options are described as the built-ins' are, and the same promises hold: defaults are its
// structs' initialisers, every key reaches its member, its ranges reject one past their bounds,
// `hmco keys` lists its keys once.
TEST(GaussianBandit, ItsDescriptionsKeepTheSamePromises) {
  config::testing::expect_defaults_are_the_initialisers(kBandit);
  config::testing::expect_structs_round_trip(kBandit);
  config::testing::expect_cell_round_trips(kBandit);
  config::testing::expect_one_past_each_bound_is_rejected(kBandit);
  config::testing::expect_key_table_lists_every_key_once();
}

TEST(GaussianBandit, TheConfigLoaderBuildsItsCells) {
  const Study s = load(kStudy);
  ASSERT_EQ(s.cells.size(), 1u);
  const CellOptions& c = s.cells[0];
  EXPECT_EQ(c.scenario, kBandit);
  ASSERT_NE(c.registered.get<BanditOptions>(), nullptr);
  EXPECT_EQ(c.registered.get<BanditOptions>()->optimum, kOptimum);
  EXPECT_EQ(c.learning.horizon, 1);   // the bandit's defaults of shared keys
  EXPECT_EQ(c.learning.gamma, 0.0);
  ASSERT_EQ(c.agents.size(), 1u);
  EXPECT_EQ(c.agents[0].init, std::vector<double>{-1.0});
  EXPECT_EQ(s.param_names(), std::vector<std::string>{"machine.action"});
  // The resolved config reloads to the same study (every default written out).
  const Study again = load(s.resolved_toml);
  EXPECT_EQ(again.resolved_toml, s.resolved_toml);
  EXPECT_TRUE(again.cells[0] == c);
  // Sweeps and --set reach its keys like any other.
  const Study swept = load(kStudy, {"sweep.\"scenario.optimum\"=[0.5, 2.0]", "agents.machine.init.action=0.25"});
  ASSERT_EQ(swept.cells.size(), 2u);
  EXPECT_EQ(swept.cells[1].registered.get<BanditOptions>()->optimum, 2.0);
  EXPECT_EQ(swept.cells[1].agents[0].init, std::vector<double>{0.25});
  EXPECT_EQ(swept.axes.at(0).variable, "optimum");
}

TEST(GaussianBandit, ItsKeysAreScopedAndRanged) {
  std::string joystick_key = kStudy;
  joystick_key.replace(joystick_key.find("optimum = 1.5"), 13, "optimum = 1.5\nscreen = 3");
  EXPECT_NE(config_error(joystick_key).find("scenario.screen is a joystick key, unknown in a bandit study"),
            std::string::npos)
      << config_error(joystick_key);
  EXPECT_NE(config_error("[scenario]\nkind = \"joystick\"\noptimum = 1\n")
                .find("scenario.optimum is a bandit key, unknown in a joystick study"),
            std::string::npos);
  std::string far = kStudy;
  far.replace(far.find("optimum = 1.5"), 13, "optimum = 5000");
  EXPECT_NE(config_error(far).find("scenario.optimum = 5000 is out of range: allowed [-1000, 1000]"),
            std::string::npos)
      << config_error(far);
  // Studies built in code meet the same rules (hmco::is_valid calls the registration's check).
  CellOptions c = load(kStudy).cells[0];
  c.registered = AnyOptions(BanditOptions{-2e3});
  std::string why;
  EXPECT_FALSE(is_valid(c, &why));
  EXPECT_EQ(why, "scenario.optimum = -2000.0 is out of range: allowed [-1000, 1000]");
}

TEST(GaussianBandit, LearningConvergesOnTheKnownOptimum) {
  const Study study = load(kStudy);
  const auto records = run_all(study, 2, 0);
  std::vector<double> final_theta;
  for (const auto& [run, rec] : records) {
    EXPECT_NE(rec.status, Status::kDiverged) << "run " << run;
    // Its declared outputs (gaussian_bandit.cpp): the loop's mean action per update, the optimum.
    const std::vector<double> mean_action = output_of(rec, study, "mean_action");
    ASSERT_EQ(static_cast<int>(mean_action.size()), rec.rows) << run;
    EXPECT_TRUE(std::isnan(mean_action[0]));
    for (int u = 1; u < rec.rows; ++u) EXPECT_TRUE(std::isfinite(mean_action[u])) << run << " " << u;
    EXPECT_EQ(final_of(rec, study, "optimum_final"), study.cells[0].registered.get<BanditOptions>()->optimum);
    final_theta.push_back(rec.theta_final.at(0));
  }
  const MeanSe m = mean_se(final_theta);
  ASSERT_GT(m.se, 0.0);
  // Started 2.5 away; the mean of the final θ must be within 4 standard errors of c = 1.5.
  EXPECT_NEAR(m.mean, kOptimum, 4.0 * m.se) << "mean " << m.mean << ", se " << m.se;
  EXPECT_LT(m.se, 0.05) << "the runs settle near the optimum";
}

TEST(GaussianBandit, RunsAreBitIdenticalForAnyThreadAndLaneCount) {
  Study study = load(kStudy, {"study.replicates=12", "learning.max_updates=10"});
  check_batched_equals_serial(study);
}

}  // namespace
}  // namespace hmco::testing
