// The joystick's adapting human (engine/MODEL.md §6.4, engine/scenarios/joystick/joystick_human.hpp): the
// two-state update against a hand recursion over the simulated cursor steps, an episode without
// movement, a human that cannot change leaving every result bit-identical, one_state = two_state
// without fast learning, batched = serial, and a human alone following the model's mean trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/runner.hpp"
#include "engine/scenarios/joystick/joystick.hpp"
#include "engine/scenarios/joystick/joystick_human.hpp"
#include "tests/engine/one_joystick_lane.hpp"
#include "tests/engine/record_compare.hpp"
#include "tests/engine/study_fixtures.hpp"

namespace hmco {
namespace {

using testing::deg;

JoystickHumanOptions human(JoystickAdapt adapt, double af, double bf, double as, double bs, double x0 = 0.0) {
  JoystickHumanOptions h;
  h.adapt = adapt;
  h.retention_fast = af;
  h.rate_fast = bf;
  h.retention_slow = as;
  h.rate_slow = bs;
  h.x0_rad = x0;
  return h;
}

// One scenario over one lane of `cell`, its run started.
// θ = 0: the machine holds still while the human adapts.
struct OneLane : testing::OneJoystickLane {
  OneLane(const CellOptions& cell, double sigma) : OneJoystickLane(cell, 0.0, sigma) {}
};

TEST(JoystickHuman, UpdateFollowsTheHandRecursionOverTheSimulatedCursorSteps) {
  CellOptions cell = testing::joystick_cell(40.0, 5.0);
  joystick_options(cell).start = StartMode::kRandom;
  const JoystickHumanOptions h = human(JoystickAdapt::kTwoState, 0.59, 0.21, 0.992, 0.02, deg(3.0));
  cell.registered.set(h);
  OneLane one(cell, 0.3);
  JoystickScenario& j = one.joystick;
  TwoState x{0.0, deg(3.0)};
  EXPECT_EQ(j.output_state(JoystickScenario::kHumanXState, 0), x.total());
  for (int episode = 0; episode < 25; ++episode) {
    double sum = 0.0;
    int moves = 0;
    for (int k = 0; k < 15 + 3 * episode % 20; ++k) {
      const double px = j.cursor_x[0], py = j.cursor_y[0], tx = j.target_x[0], ty = j.target_y[0];
      one.step();
      const double mx = j.cursor_x[0] - px, my = j.cursor_y[0] - py;
      if (std::hypot(mx, my) > 1e-12) {
        sum += std::atan2((tx - px) * my - (ty - py) * mx, (tx - px) * mx + (ty - py) * my);
        ++moves;
      }
      if (j.step_remaining2[0] <= 1.0) break;  // reached (reach radius 1)
    }
    j.end_episode(0);
    const double e = moves > 0 ? sum / moves : 0.0;
    x = {0.59 * x.fast + 0.21 * e, 0.992 * x.slow + 0.02 * e};  // x_i ← A_i x_i + B_i e_n
    EXPECT_DOUBLE_EQ(j.human_fast[0], x.fast) << "episode " << episode;
    EXPECT_DOUBLE_EQ(j.human_slow[0], x.slow) << "episode " << episode;
    EXPECT_DOUBLE_EQ(j.output_state(JoystickScenario::kHumanXState, 0), x.total());
    j.start_episode(0);
  }
  EXPECT_GT(x.total(), deg(10.0));  // e ≈ β − θ − x > 0: the human learns to compensate the twist
}

TEST(JoystickHuman, TheErrorSignDrivesXTowardsTheTwist) {
  // x = 0, θ = 0, β = 30°, a nearly noiseless action: e_1 ≈ β, so x_1 ≈ (B_f + B_s)·β > 0.
  CellOptions cell = testing::joystick_cell(30.0);
  cell.registered.set(human(JoystickAdapt::kTwoState, 0.59, 0.21, 0.992, 0.02));
  OneLane one(cell, 1e-300);
  for (int k = 0; k < 5; ++k) one.step();
  one.joystick.end_episode(0);
  EXPECT_NEAR(one.joystick.output_state(JoystickScenario::kHumanXState, 0), 0.23 * deg(30.0), 1e-9);
}

TEST(JoystickHuman, AnEpisodeWithoutMovementHasNoError) {
  CellOptions cell = testing::joystick_cell(180.0);  // ψ = 180°: the command points into the corner
  const JoystickHumanOptions h = human(JoystickAdapt::kTwoState, 0.5, 0.21, 0.9, 0.02, deg(10.0));
  cell.registered.set(h);
  OneLane one(cell, 1e-300);
  JoystickScenario& j = one.joystick;
  j.end_episode(0);  // no step at all: e = 0
  EXPECT_DOUBLE_EQ(j.output_state(JoystickScenario::kHumanXState, 0), 0.9 * deg(10.0));
  // A pinned cursor: at (0, 0) with the target at (L, L) and β − x − θ ≈ 180°, the wall stops every step.
  j.cursor_x[0] = j.cursor_y[0] = 0.0;
  j.target_x[0] = j.target_y[0] = j.screen[0];
  for (int k = 0; k < 10; ++k) one.step();
  EXPECT_EQ(j.cursor_x[0], 0.0);
  j.end_episode(0);
  EXPECT_DOUBLE_EQ(j.output_state(JoystickScenario::kHumanXState, 0), 0.9 * 0.9 * deg(10.0));
}

Study learning_study(CellOptions c, const JoystickHumanOptions* h, int replicates = 6) {
  c.learning.n_max = 20;
  c.learning.max_updates = 8;
  if (h) c.registered.set(*h);
  return testing::single_cell_study(c, replicates, 7);
}

// The fast lanes (rotation), the slow ones (human noise, linear_x field) and the rbf vector path.
std::vector<CellOptions> variants() {
  CellOptions rotation = testing::joystick_cell(30.0);
  CellOptions noisy = testing::joystick_cell(30.0);
  joystick_options(noisy).human_noise_rad = deg(10.0);
  joystick_options(noisy).twist_field = TwistField::kLinearX;
  joystick_options(noisy).twist_end_rad = deg(60.0);
  CellOptions rbf = testing::joystick_cell(30.0, 0.0, 2);
  return {rotation, noisy, rbf};
}

TEST(JoystickHuman, AHumanThatCannotChangeLeavesEveryResultBitIdentical) {
  // A = 1, B = 0, x0 = 0: x ← 1·x + 0·e = 0 exactly, so the adaptation path runs and changes nothing.
  const JoystickHumanOptions frozen = human(JoystickAdapt::kTwoState, 1.0, 0.0, 1.0, 0.0);
  for (const CellOptions& c : variants()) {
    const Study fixed_study = learning_study(c, nullptr), still_study = learning_study(c, &frozen);
    const auto fixed = run_all(fixed_study, 1, 4);
    const auto still = run_all(still_study, 2, 3);
    EXPECT_EQ(study_run_outputs(fixed_study).size(), 0u) << "a fixed joystick human: no outputs";
    for (const auto& [run, rec] : fixed) {
      const RunRecord& s = still.at(run);
      expect_identical(rec, s);
      EXPECT_TRUE(rec.outputs.empty());
      const std::vector<double> x = output_of(s, still_study, "human_x");
      ASSERT_EQ(static_cast<int>(x.size()), s.rows);
      for (double v : x) EXPECT_EQ(v, 0.0);
      EXPECT_EQ(final_of(s, still_study, "human_x_final"), 0.0);
    }
  }
}

TEST(JoystickHuman, OneStateIsTwoStateWithoutFastLearning) {
  const JoystickHumanOptions one = human(JoystickAdapt::kOneState, 0.59, 0.21, 0.992, 0.05, deg(2.0));
  const JoystickHumanOptions two = human(JoystickAdapt::kTwoState, 0.3, 0.0, 0.992, 0.05, deg(2.0));
  const CellOptions c = testing::joystick_cell(30.0);
  const auto a = run_all(learning_study(c, &one), 1, 4);
  const auto b = run_all(learning_study(c, &two), 2, 3);
  for (const auto& [run, rec] : a) {
    expect_identical(rec, b.at(run));
    ASSERT_EQ(rec.outputs.size(), 2u) << "human_x, human_x_final";
    EXPECT_EQ(rec.outputs, b.at(run).outputs);
  }
}

TEST(JoystickHuman, TraceHoldsXAfterEveryUpdateAndBatchedEqualsSerial) {
  const JoystickHumanOptions h = human(JoystickAdapt::kTwoState, 0.59, 0.21, 0.992, 0.02);
  for (const CellOptions& c : variants()) {
    const Study study = learning_study(c, &h, 4);
    check_batched_equals_serial(study);
    for (const auto& [run, rec] : run_all(study, 1, 4)) {
      const std::vector<double> x = output_of(rec, study, "human_x");
      ASSERT_EQ(static_cast<int>(x.size()), rec.rows) << run;
      EXPECT_EQ(x[0], 0.0);
      const double last = final_of(rec, study, "human_x_final");
      EXPECT_TRUE(std::isfinite(last));
      EXPECT_NE(last, 0.0);
    }
  }
}

TEST(JoystickHuman, AHumanAloneFollowsTheModelsMeanTrajectory) {
  // A frozen machine (box θ ∈ [0, 0]): E[e_n] = β − E[x_n] (the action noise is isotropic, so the
  // step's angle is symmetric about ψ), and the recursion is linear, so E[x_n] obeys it exactly.
  CellOptions c = testing::joystick_cell(30.0);
  c.agents[0].lower = {0.0};
  c.agents[0].upper = {0.0};
  c.learning.n_min = c.learning.n_max = 10;  // 10 episodes per update
  c.learning.max_updates = 12;
  c.learning.patience = 1000;                // the run goes on while only the human learns
  const JoystickHumanOptions h = human(JoystickAdapt::kTwoState, 0.59, 0.21, 0.992, 0.02);
  c.registered.set(h);
  const int runs = 64;
  const Study study = testing::single_cell_study(c, runs, 3);
  const auto records = run_all(study, 2, 16);
  const int rows = 13;
  std::vector<double> sum(rows, 0.0), sum2(rows, 0.0);
  for (const auto& [run, rec] : records) {
    const std::vector<double> x = output_of(rec, study, "human_x");
    ASSERT_EQ(static_cast<int>(x.size()), rows);
    for (int u = 0; u < rows; ++u) {
      sum[u] += x[u];
      sum2[u] += x[u] * x[u];
    }
  }
  TwoState x;
  const double beta = deg(30.0);
  for (int u = 1; u < rows; ++u) {
    for (int n = 0; n < 10; ++n) x = adapt_two_state(h, x, beta - x.total());
    const double mean = sum[u] / runs;
    const double se = std::sqrt(std::max(sum2[u] / runs - mean * mean, 0.0) / (runs - 1));
    EXPECT_NEAR(mean, x.total(), 4.0 * se + 1e-3 * beta) << "update " << u;  // 4 SE; walls bend a few steps
  }
  EXPECT_NEAR(x.total() / beta, 0.72, 0.01);  // after 120 trials, on its way to the fixed point 0.75
}

}  // namespace
}  // namespace hmco
