// A task that changes (engine/MODEL.md §6.5, engine/scenarios/joystick/twist_schedule.hpp): the share of Δβ
// after each update, the β the joystick applies (every twist field; fast, slow and rbf lanes), the
// runner's rule that no run converges before the change is complete, the validation of the keys,
// and runs that learn β and then follow a step to β + Δβ.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/fast_math.hpp"
#include "engine/runner.hpp"
#include "engine/scenarios/joystick/joystick.hpp"
#include "engine/scenarios/joystick/joystick_human.hpp"
#include "engine/scenarios/joystick/twist_schedule.hpp"
#include "tests/engine/one_joystick_lane.hpp"
#include "tests/engine/record_compare.hpp"
#include "tests/engine/study_fixtures.hpp"

namespace hmco {
namespace {

TEST(TwistChange, FractionIsAStepOrALinearDrift) {
  EXPECT_EQ(twist_change_fraction(0, 1, 1), 0.0);
  EXPECT_EQ(twist_change_fraction(1, 1, 1), 1.0);  // a step after update 1
  EXPECT_EQ(twist_change_fraction(4, 5, 1), 0.0);
  EXPECT_EQ(twist_change_fraction(5, 5, 1), 1.0);
  EXPECT_EQ(twist_change_fraction(5, 5, 4), 0.25);  // a drift over 4 updates: 1/4 after update 5
  EXPECT_EQ(twist_change_fraction(7, 5, 4), 0.75);
  EXPECT_EQ(twist_change_fraction(8, 5, 4), 1.0);
  EXPECT_EQ(twist_change_fraction(100000, 5, 4), 1.0);
  EXPECT_EQ(twist_settled_update(5, 1), 5);
  EXPECT_EQ(twist_settled_update(5, 4), 8);
}

// One lane of `cell` driven by hand: start the run, then set the update count and tell the scenario.
struct OneLane : testing::OneJoystickLane {
  explicit OneLane(const CellOptions& cell) : OneJoystickLane(cell, 0.25, 0.1) {}
};

TEST(TwistChange, TheJoystickAppliesTheShiftedFieldAfterEveryUpdate) {
  const double beta0 = 0.5, beta1 = 0.875, delta = 1.0;  // [rad]
  for (TwistField field : {TwistField::kUniform, TwistField::kLinearX, TwistField::kVortex}) {
    CellOptions cell = testing::joystick_cell(0.0);
    joystick_options(cell).twist_field = field;
    joystick_options(cell).twist_rad = beta0;
    joystick_options(cell).twist_end_rad = field == TwistField::kUniform ? beta0 : beta1;
    joystick_options(cell).twist_change_rad = delta;
    joystick_options(cell).twist_change_update = 3;
    joystick_options(cell).twist_change_span = 2;
    OneLane one(cell);
    const double screen = joystick_options(cell).screen, half = screen / 2;
    for (int t = 0; t <= 6; ++t) {
      one.after_update(t);
      const double shift = delta * twist_change_fraction(t, 3, 2);  // 0, 0, 0, 0.5, 1, 1, 1
      EXPECT_EQ(shift, t < 3 ? 0.0 : (t == 3 ? 0.5 : 1.0));
      for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 60.0}, {half, half}, {screen, screen}}) {
        double want = beta0 + shift;
        if (field == TwistField::kLinearX) want += (beta1 - beta0) * x / screen;
        if (field == TwistField::kVortex)
          want += (beta1 - beta0) * std::sqrt((x - half) * (x - half) + (y - half) * (y - half)) /
                  (half * std::numbers::sqrt2);
        EXPECT_DOUBLE_EQ(one.joystick.twist_at(0, x, y), want) << "field " << int(field) << ", t " << t;
      }
      if (field == TwistField::kUniform) {  // a fast lane: ψ = β_t − θ cached by policy_changed
        double s = 0, c = 0;
        sincos_radians(beta0 + shift - 0.25, &s, &c);
        EXPECT_EQ(one.joystick.sin_psi[0], s) << t;
        EXPECT_EQ(one.joystick.cos_psi[0], c) << t;
      }
    }
    EXPECT_EQ(one.joystick.task_settled_update(0), 4);
  }
}

// A task that changes and a human who adapts, together: after every update and every human update
// a fast lane's cached ψ is (β₀ + Δβ·f(t)) − x − θ, the shifted twist less the human's compensation.
TEST(TwistChange, AnAdaptingHumanAimsAtTheShiftedTwist) {
  const double beta0 = 0.5, delta = 1.0, theta = 0.25;  // [rad]
  CellOptions cell = testing::joystick_cell(0.0);
  joystick_options(cell).twist_rad = joystick_options(cell).twist_end_rad = beta0;
  joystick_options(cell).twist_change_rad = delta;
  joystick_options(cell).twist_change_update = 2;
  joystick_options(cell).twist_change_span = 3;
  joystick_options(cell).start = StartMode::kRandom;
  JoystickHumanOptions h;
  h.adapt = JoystickAdapt::kTwoState;
  h.x0_rad = 0.1;
  cell.registered.set(h);
  testing::OneJoystickLane one(cell, theta, 0.1);
  const auto expect_psi = [&](int t, const char* when) {
    const double x = one.joystick.output_state(JoystickScenario::kHumanXState, 0);
    double s = 0, c = 0;
    sincos_radians((beta0 + delta * twist_change_fraction(t, 2, 3)) - x - theta, &s, &c);
    EXPECT_EQ(one.joystick.sin_psi[0], s) << when << ", t " << t;
    EXPECT_EQ(one.joystick.cos_psi[0], c) << when << ", t " << t;
  };
  double last_x = one.joystick.output_state(JoystickScenario::kHumanXState, 0);
  for (int t = 0; t <= 6; ++t) {
    one.after_update(t);
    expect_psi(t, "after the update");
    for (int k = 0; k < 20; ++k) one.step();  // an episode the human learns from
    one.joystick.end_episode(0);
    EXPECT_NE(one.joystick.output_state(JoystickScenario::kHumanXState, 0), last_x) << "the human did not adapt, t " << t;
    last_x = one.joystick.output_state(JoystickScenario::kHumanXState, 0);
    expect_psi(t, "after the human's update");
  }
  EXPECT_EQ(one.joystick.task_settled_update(0), 4);
}

// After the whole change a lane steps exactly as a lane of the stationary task β₀ + Δβ with the same
// stream: β₀ = 0.5, Δβ = 1 rad add up exactly to 1.5. Covers the fast, slow (human noise) and rbf paths.
TEST(TwistChange, AfterTheChangeALaneStepsAsTheStationaryTaskWithTheNewTwist) {
  for (int variant = 0; variant < 3; ++variant) {
    const int grid = variant == 2 ? 3 : 0;
    CellOptions changing = testing::joystick_cell(0.0, 0.0, grid);
    joystick_options(changing).twist_rad = joystick_options(changing).twist_end_rad = 0.5;
    joystick_options(changing).twist_change_rad = 1.0;
    joystick_options(changing).twist_change_update = 2;
    if (variant == 1) joystick_options(changing).human_noise_rad = 0.2;
    CellOptions fixed = changing;
    joystick_options(fixed).twist_rad = joystick_options(fixed).twist_end_rad = 1.5;
    joystick_options(fixed).twist_change_rad = 0.0;
    Study study = testing::single_cell_study(changing, 1);
    study.cells.push_back(fixed);
    Lanes lanes = make_lanes(study, 2);
    JoystickScenario joystick(&lanes);
    const AgentLanes& agent = lanes.agents[0];
    for (int lane = 0; lane < 2; ++lane) {
      lanes.cell[lane] = &study.cells[lane];
      lanes.active[lane] = 1;
      lanes.stream_id[lane] = 7;
      for (int h = 0; h < agent.params; ++h) lanes.agents[0].theta(lane, h) = 0.1 * (h + 1);
      lanes.agents[0].sigma[lane] = 0.1;
      lanes.agents[0].sigma_sqrt[lane] = std::sqrt(0.1);
      joystick.start_run(lane);
      lanes.agents[0].updates[lane] = 5;
      joystick.policy_changed(lane);
    }
    for (int k = 0; k < 20; ++k) {
      joystick.step(0, 2);
      EXPECT_EQ(lanes.reward[0], lanes.reward[1]) << "variant " << variant << ", step " << k;
      EXPECT_EQ(joystick.cursor_x[0], joystick.cursor_x[1]);
      EXPECT_EQ(joystick.cursor_y[0], joystick.cursor_y[1]);
      for (int h = 0; h < agent.params; ++h) EXPECT_EQ(agent.score(0, h), agent.score(1, h));
      for (int lane = 0; lane < 2; ++lane) lanes.run_steps[lane] += 1;
    }
  }
}

CellOptions calm_cell() {
  CellOptions c = testing::joystick_cell(10.0);
  c.learning.n_min = 4;
  c.learning.n_max = 8;
  c.learning.max_updates = 20;
  c.learning.theta_tol = 1e9;  // every update is calm: converged as soon as the rule allows
  c.learning.patience = 1;
  return c;
}

TEST(TwistChange, NoRunConvergesBeforeTheChangeIsComplete) {
  for (const auto& [run, rec] : run_all(testing::single_cell_study(calm_cell(), 4), 1, 4)) {
    EXPECT_EQ(rec.status, Status::kConverged);
    EXPECT_EQ(rec.n_updates, 1) << run;  // a stationary task: converged after its first calm update
  }
  CellOptions c = calm_cell();
  joystick_options(c).twist_change_rad = testing::deg(30);
  joystick_options(c).twist_change_update = 4;
  joystick_options(c).twist_change_span = 3;  // β changes after updates 4, 5, 6; settled from update 6 on
  for (const auto& [run, rec] : run_all(testing::single_cell_study(c, 4), 2, 3)) {
    EXPECT_EQ(rec.status, Status::kConverged);
    EXPECT_EQ(rec.n_updates, 6) << run;
  }
}

TEST(TwistChange, ZeroChangeLeavesEveryResultBitIdentical) {
  CellOptions plain = calm_cell();
  plain.learning.theta_tol = 1e-3;
  plain.learning.max_updates = 6;
  CellOptions zero = plain;
  joystick_options(zero).twist_change_update = 3;
  joystick_options(zero).twist_change_span = 2;  // Δβ = 0: the schedule's keys change nothing
  const auto a = run_all(testing::single_cell_study(plain, 6), 1, 4);
  const auto b = run_all(testing::single_cell_study(zero, 6), 2, 3);
  for (const auto& [run, rec] : a) expect_identical(rec, b.at(run));
}

TEST(TwistChange, TheKeysAreCheckedAgainstTheRunLength) {
  CellOptions c = calm_cell();  // max_updates = 20
  joystick_options(c).twist_change_rad = 0.5;
  joystick_options(c).twist_change_update = 19;
  EXPECT_TRUE(is_valid(c, nullptr));
  joystick_options(c).twist_change_update = 20;  // no update left after the change
  const std::optional<OptionViolation> v = find_violation(c);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->key, "scenario.twist_change_update");
  EXPECT_EQ(v->message,
            "scenario.twist_change_update = 20 leaves no policy update after the task change "
            "(scenario.twist_change_deg ≠ 0): allowed [1, learning.max_updates − 1 = 19]");
  joystick_options(c).twist_change_rad = 0.0;  // a stationary task: the update is not used
  EXPECT_TRUE(is_valid(c, nullptr));
}

// The thesis' joystick (LM, harmonic α₀ = 0.9) learns β = 10°, and after a step to 70° at update 20
// follows it: θ at the change within 5° of β, the final θ within 5° of β + Δβ, for most runs (the
// other runs land on a winding alias; 20 runs, counts with a wide margin).
TEST(TwistChange, RunsLearnTheTwistAndFollowAStep) {
  CellOptions c = testing::joystick_cell(10.0);
  c.learning.n_min = 10;
  c.learning.n_max = 50;
  c.learning.max_updates = 60;
  c.learning.patience = 100;
  joystick_options(c).twist_change_rad = testing::deg(60);
  joystick_options(c).twist_change_update = 20;
  int before = 0, after = 0;
  const auto runs = run_all(testing::single_cell_study(c, 20, 3), 2, 8);
  for (const auto& [run, rec] : runs) {
    ASSERT_EQ(rec.n_updates, 60);
    const double at_change = rec.theta[20] * 180 / std::numbers::pi;  // row t = θ after update t (H = 1)
    const double end = rec.theta_final[0] * 180 / std::numbers::pi;
    before += std::fabs(at_change - 10) <= 5;
    after += std::fabs(end - 70) <= 5;
  }
  EXPECT_GE(before, 14);
  EXPECT_GE(after, 14);
}

}  // namespace
}  // namespace hmco
