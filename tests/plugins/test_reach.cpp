// The example scenario examples/scenarios/reach, linked into this test: its registration through
// the config layer (keys, defaults, rules), its step against its README's equations written out
// again, the numbers its README states, its score against the log-density of the gains it draws,
// and runs bit-identical for any thread and lane count.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/study_builders.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/key_schema.hpp"
#include "studies/config/study_loader.hpp"
#include "tests/engine/record_compare.hpp"
#include "tests/plugins/reach_linked.hpp"
#include "tests/studies/option_field_checks.hpp"

namespace hmco::testing {
namespace {

using reach::ReachOptions;
using reach::ReachScenario;

std::string config_error(const std::vector<std::string>& overrides) {
  try {
    reach_study(overrides);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ReachRegistration, ItsStudyFileLoadsThroughTheConfigLayer) {
  const Study s = reach_study();
  ASSERT_EQ(s.cells.size(), 3u);  // the delay sweep
  EXPECT_EQ(s.cells[0].scenario, kReach);
  const ReachOptions* o = s.cells[2].registered.get<ReachOptions>();
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->human_delay, 0.15);
  EXPECT_EQ(o->target_spread, 0.2);
  EXPECT_EQ(o->inertia, ReachOptions{}.inertia) << "the key's default is the struct's";
  EXPECT_EQ(s.cells[0].learning.horizon, 90);  // its defaults of shared keys
  EXPECT_EQ(s.cells[0].learning.gamma, 0.98);
  EXPECT_EQ(s.param_names(), (std::vector<std::string>{"machine.stiffness", "machine.damping"}));
  EXPECT_EQ(s.param_units(), (std::vector<std::string>{"N m/rad", "N m s/rad"}));
  EXPECT_EQ(s.axes.at(0).variable, "human_delay");
  const Study again = config::load_study_text(s.resolved_toml, {}, "resolved");
  EXPECT_EQ(again.resolved_toml, s.resolved_toml);
  EXPECT_TRUE(again.cells[1] == s.cells[1]);
  const std::string keys = config::describe_keys();
  EXPECT_NE(keys.find("| `scenario.human_delay` | float | s | `0.1` | [0, 1], at most 60 steps of scenario.dt | (reach) d, the "
                      "human's reaction delay"),
            std::string::npos);
  EXPECT_NE(keys.find("`agents.<name>.init.damping`"), std::string::npos);
  // A study that sets nothing gets ReachOptions' initialisers and the registration's shared defaults.
  const Study plain = config::load_study_text("[scenario]\nkind = \"reach\"\n[[agents]]\nname = \"machine\"\n", {},
                                              "plain.toml");
  EXPECT_TRUE(*plain.cells[0].registered.get<ReachOptions>() == ReachOptions{});
  EXPECT_EQ(plain.cells[0].agents[0].init, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(plain.cells[0].agents[0].sigma, 0.01);
}

// Its options are described as the built-ins' are, and the same promises hold
// (tests/studies/option_field_checks.hpp): defaults are the initialisers, every key reaches its
// member, its ranges reject one past their bounds, `hmco keys` lists its keys once.
TEST(ReachRegistration, ItsDescriptionsKeepTheSamePromises) {
  config::testing::expect_defaults_are_the_initialisers(kReach);
  config::testing::expect_structs_round_trip(kReach);
  config::testing::expect_cell_round_trips(kReach);
  config::testing::expect_one_past_each_bound_is_rejected(kReach);
  config::testing::expect_key_table_lists_every_key_once();
}

TEST(ReachRegistration, BrokenRulesNameTheirKey) {
  EXPECT_NE(config_error({"scenario.joint_inertia=0"}).find("scenario.joint_inertia = 0 is out of range: allowed (0, 1000]"),
            std::string::npos)
      << config_error({"scenario.joint_inertia=0"});
  const std::string slow = config_error({"scenario.dt=0.005", "sweep.\"scenario.human_delay\"=[0.5]"});
  EXPECT_NE(slow.find("scenario.human_delay = 0.5 s is more than 60 steps of scenario.dt"), std::string::npos) << slow;
  EXPECT_NE(config_error({"scenario.screen=3"}).find("scenario.screen is a joystick key, unknown in a reach study"),
            std::string::npos);
  // Studies built in code meet the same rules.
  CellOptions c = reach_study().cells[0];
  c.agents.push_back(c.agents[0]);
  c.agents[1].name = "second";
  std::string why;
  EXPECT_FALSE(is_valid(c, &why));
  EXPECT_EQ(why, "agents: a reach study has 2 agents: allowed exactly one (the machine)");
}

// The README's equations, written out again for one episode with fixed gains and no torque noise.
struct Episode {
  std::vector<double> angle, rate, reward;
  double G = 0;
};

Episode readme_episode(const ReachOptions& o, const LearningOptions& l, double k_m, double b_m, double target) {
  const int nd = static_cast<int>(std::lround(o.human_delay / l.dt));
  Episode e;
  e.angle = {0.0};
  e.rate = {0.0};
  double discount = 1.0;
  for (int t = 0; t < l.horizon; ++t) {
    const double q_seen = t - nd >= 0 ? e.angle[t - nd] : 0.0, w_seen = t - nd >= 0 ? e.rate[t - nd] : 0.0;
    const double tau_h = o.human_stiffness * (target - q_seen) - o.human_damping * w_seen;
    const double tau_m = k_m * (target - e.angle[t]) - b_m * e.rate[t];
    const double w = e.rate[t] + l.dt * (tau_h + tau_m - o.friction * e.rate[t]) / o.inertia;
    const double q = e.angle[t] + l.dt * w;
    const double r = -((target - q) * (target - q) + o.effort * tau_m * tau_m) * l.dt;
    e.angle.push_back(q);
    e.rate.push_back(w);
    e.reward.push_back(r);
    e.G += discount * r;
    discount *= l.gamma;
  }
  return e;
}

// One lane of the scenario at θ with Σ = `sigma`, its first episode stepped to the end.
struct Lane {
  Study study;
  Lanes lanes;
  std::unique_ptr<ReachScenario> scenario;
  Episode stepped;
};

std::unique_ptr<Lane> first_episode(const CellOptions& cell, double k, double b, double sigma) {
  auto l = std::make_unique<Lane>();
  l->study = single_cell_study(cell, 1, 5, "reach");
  l->lanes = make_lanes(l->study, 1);
  l->lanes.cell[0] = &l->study.cells[0];
  AgentLanes& machine = l->lanes.agents[0];
  machine.theta(0, 0) = k;
  machine.theta(0, 1) = b;
  machine.sigma[0] = sigma;
  machine.sigma_sqrt[0] = std::sqrt(sigma);
  l->scenario = std::make_unique<ReachScenario>(&l->lanes);
  l->scenario->start_run(0);
  l->stepped.angle = {l->scenario->angle[0]};
  l->stepped.rate = {l->scenario->rate[0]};
  double discount = 1.0;
  for (int t = 0; t < cell.learning.horizon; ++t) {
    l->scenario->step(0, 1);
    l->lanes.episode_steps[0] += 1;
    l->lanes.run_steps[0] += 1;
    l->stepped.angle.push_back(l->scenario->angle[0]);
    l->stepped.rate.push_back(l->scenario->rate[0]);
    l->stepped.reward.push_back(l->lanes.reward[0]);
    l->stepped.G += discount * l->lanes.reward[0];
    discount *= cell.learning.gamma;
  }
  return l;
}

CellOptions quiet_cell(double delay) {
  CellOptions c = reach_study({"scenario.human_torque_noise=0", "scenario.target_spread=0",
                               "sweep.\"scenario.human_delay\"=[" + std::to_string(delay) + "]"})
                      .cells[0];
  return c;
}

TEST(ReachDynamics, AnEpisodeIsTheReadmeEquations) {
  for (double delay : {0.0, 0.05, 0.15, 1.0}) {
    const CellOptions cell = quiet_cell(delay);
    const ReachOptions& o = *cell.registered.get<ReachOptions>();
    for (auto [k, b] : {std::pair{0.0, 0.0}, std::pair{1.2, 0.45}, std::pair{-0.3, 2.0}}) {
      const auto lane = first_episode(cell, k, b, 1e-300);  // √Σ = 1e-150: the gains are θ
      const Episode want = readme_episode(o, cell.learning, lane->scenario->stiffness[0], lane->scenario->damping[0],
                                          lane->scenario->goal[0]);
      EXPECT_EQ(lane->scenario->goal[0], 0.5);
      EXPECT_EQ(lane->stepped.angle, want.angle) << "delay " << delay << " θ = (" << k << ", " << b << ")";
      EXPECT_EQ(lane->stepped.rate, want.rate);
      EXPECT_EQ(lane->stepped.reward, want.reward);
    }
  }
}

// README.md: "the deterministic return at θ = (0, 0) with the defaults is ≈ −0.069; the best gains
// are about θ* ≈ (1.2 N m/rad, 0.45 N m s/rad) (≈ −0.052)", and the delay is what assistance is for.
TEST(ReachDynamics, TheReadmeNumbers) {
  const CellOptions cell = quiet_cell(0.1);
  const ReachOptions& o = *cell.registered.get<ReachOptions>();
  const double alone = readme_episode(o, cell.learning, 0.0, 0.0, 0.5).G;
  const double best = readme_episode(o, cell.learning, 1.2, 0.45, 0.5).G;
  EXPECT_NEAR(alone, -0.0686, 5e-4);
  EXPECT_NEAR(best, -0.0524, 5e-4);
  for (double dk : {-0.2, 0.2})
    EXPECT_LT(readme_episode(o, cell.learning, 1.2 + dk, 0.45, 0.5).G, best) << "θ* is a maximum along k_m";
  for (double db : {-0.1, 0.1})
    EXPECT_LT(readme_episode(o, cell.learning, 1.2, 0.45 + db, 0.5).G, best) << "θ* is a maximum along b_m";
  ReachOptions prompt = o;
  prompt.human_delay = 0.0;
  EXPECT_GT(readme_episode(prompt, cell.learning, 0.0, 0.0, 0.5).G, alone) << "the delay costs the human alone";
}

// The score the scenario adds when it draws the episode's gains is ∇_θ log N(k̃; θ, Σ I), checked
// against a central finite difference of that log-density at the gains it drew.
TEST(ReachScore, IsTheGradientOfTheLogDensityOfTheDrawnGains) {
  const CellOptions cell = reach_study().cells[1];
  for (int trial = 0; trial < 20; ++trial) {
    const double sigma = 0.001 * (1 + trial), k = 0.1 * trial, b = 0.5 - 0.05 * trial;
    CellOptions c = cell;
    Study study = single_cell_study(c, 1, 40 + trial, "reach");
    Lanes lanes = make_lanes(study, 1);
    lanes.cell[0] = &study.cells[0];
    AgentLanes& machine = lanes.agents[0];
    machine.theta(0, 0) = k;
    machine.theta(0, 1) = b;
    machine.sigma[0] = sigma;
    machine.sigma_sqrt[0] = std::sqrt(sigma);
    ReachScenario scenario(&lanes);
    scenario.start_run(0);
    const double drawn[2] = {scenario.stiffness[0], scenario.damping[0]};
    const double theta[2] = {k, b};
    for (int i = 0; i < 2; ++i) {
      const auto log_pi = [&](double x) {
        double s = 0;
        for (int j = 0; j < 2; ++j) {
          const double m = j == i ? x : theta[j];
          s += -(drawn[j] - m) * (drawn[j] - m) / (2 * sigma) - 0.5 * std::log(2 * std::numbers::pi * sigma);
        }
        return s;
      };
      const double h = 1e-6, fd = (log_pi(theta[i] + h) - log_pi(theta[i] - h)) / (2 * h);
      EXPECT_NEAR(machine.score(0, i), fd, 1e-6 * std::max(1.0, std::fabs(fd))) << "trial " << trial << " gain " << i;
    }
    // Steps add nothing: the gains are held for the episode.
    const double before[2] = {machine.score(0, 0), machine.score(0, 1)};
    for (int t = 0; t < 5; ++t) {
      scenario.step(0, 1);
      lanes.episode_steps[0] += 1;
      lanes.run_steps[0] += 1;
    }
    EXPECT_EQ(machine.score(0, 0), before[0]);
    EXPECT_EQ(machine.score(0, 1), before[1]);
  }
}

TEST(ReachRunner, BatchedEqualsSerialBitForBit) {
  // Three cells (the delay sweep), paired streams, torque noise and random targets.
  const Study study = reach_study({"study.replicates=5", "learning.max_updates=6", "learning.n_min=10",
                                   "learning.n_max=30"});
  check_batched_equals_serial(study);
  const Study independent = reach_study({"study.replicates=4", "study.streams=\"independent\"",
                                         "learning.max_updates=4", "learning.n_min=5", "learning.n_max=20"});
  check_batched_equals_serial(independent);
}

}  // namespace
}  // namespace hmco::testing
