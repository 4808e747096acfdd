// Joystick environment (engine/MODEL.md §6.1): reward extremes, walls, done and new targets, start modes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/scenarios/joystick/joystick.hpp"
#include "study_fixtures.hpp"
#include "tests/engine/one_joystick_lane.hpp"

namespace hmco {
namespace {

using testing::deg;

// One lane of the joystick with a nearly deterministic policy (Σ = 1e-24: a = μ to 1e-12).
struct OneLane : testing::OneJoystickLane {
  explicit OneLane(double twist_deg, double theta_deg, double sigma = 1e-24, StartMode start = StartMode::kFixed)
      : OneJoystickLane(make_cell(twist_deg, theta_deg, sigma, start), deg(theta_deg), sigma) {}
  static CellOptions make_cell(double twist_deg, double theta_deg, double sigma, StartMode start) {
    CellOptions c = testing::joystick_cell(twist_deg, theta_deg);
    c.agents[0].sigma = sigma;
    joystick_options(c).start = start;
    return c;
  }
};

TEST(JoystickReward, TwoWhenMovingStraightAtTheTarget) {
  OneLane j(37.0, 37.0);  // θ = β cancels the twist
  j.place(10, 10, 40, 50);
  j.step();
  EXPECT_NEAR(j.lanes.reward[0], 2.0, 1e-9);
}

TEST(JoystickReward, ZeroWhenMovingStraightAway) {
  OneLane j(20.0, 200.0);  // θ − β = 180°
  j.place(30, 30, 40, 50);
  j.step();
  EXPECT_NEAR(j.lanes.reward[0], 0.0, 1e-9);
}

TEST(JoystickReward, OneWhenMovingAtRightAngles) {
  OneLane j(0.0, 90.0);  // μ = R(−90°) d
  j.place(30, 30, 40, 30);
  j.step();
  const double step = 1.0 / 60, d = 10.0;
  EXPECT_NEAR(j.lanes.reward[0], 1.0 + (d - std::sqrt(d * d + step * step)) / step, 1e-9);  // → 1 as Δt/d → 0
}

TEST(JoystickReward, ZeroWhenPinnedInACorner) {
  OneLane j(0.0, 180.0);  // pushes away from the target, into the corner
  j.place(0, 0, 20, 20);
  j.step();
  EXPECT_EQ(j.joystick.cursor_x[0], 0.0);
  EXPECT_EQ(j.joystick.cursor_y[0], 0.0);
  EXPECT_EQ(j.lanes.reward[0], 0.0);
}

TEST(JoystickWalls, ClampEachComponent) {
  OneLane j(0.0, 180.0, 1e-24);
  j.place(0.001, 30, 40, 30);  // moving left by Δt = 1/60 hits the wall x = 0
  j.step();
  EXPECT_EQ(j.joystick.cursor_x[0], 0.0);
  EXPECT_NEAR(j.joystick.cursor_y[0], 30.0, 1e-9);
  // Motion along the wall is 0.001; it went away from the target by that much: r = 0.
  EXPECT_NEAR(j.lanes.reward[0], 0.0, 1e-6);
  j.place(69.999, 69.999, 10, 10);  // the far corner clamps at L = 70
  j.step();
  EXPECT_EQ(j.joystick.cursor_x[0], 70.0);
  EXPECT_EQ(j.joystick.cursor_y[0], 70.0);
}

TEST(JoystickDone, WhenWithinReachAndANewTargetNext) {
  OneLane j(0.0, 0.0, 1e-24, StartMode::kContinue);
  j.place(10, 10, 10, 10 + 1.0 + 1.5 / 60);  // 1.5 steps (Δt = 1/60, unit speed) outside the reach radius
  j.step();
  EXPECT_FALSE(j.lanes.done[0]);
  j.step();
  EXPECT_TRUE(j.lanes.done[0]);
  const double old_x = j.joystick.target_x[0], old_y = j.joystick.target_y[0];
  const double cx = j.joystick.cursor_x[0], cy = j.joystick.cursor_y[0];
  j.joystick.start_episode(0);  // continue: cursor stays, the reached target is replaced
  EXPECT_EQ(j.joystick.cursor_x[0], cx);
  EXPECT_EQ(j.joystick.cursor_y[0], cy);
  EXPECT_NE(j.joystick.target_x[0], old_x);
  EXPECT_NE(j.joystick.target_y[0], old_y);
  EXPECT_GE(j.joystick.target_x[0], 0.0);
  EXPECT_LE(j.joystick.target_x[0], 70.0);
}

TEST(JoystickStart, FixedRandomAndContinue) {
  OneLane fixed(0.0, 0.0, 0.1, StartMode::kFixed);
  fixed.place(3, 4, 5, 6);
  fixed.lanes.done[0] = 0;
  fixed.joystick.start_episode(0);
  EXPECT_EQ(fixed.joystick.cursor_x[0], 35.0);
  EXPECT_EQ(fixed.joystick.cursor_y[0], 35.0);
  EXPECT_NE(fixed.joystick.target_x[0], 5.0);

  OneLane random(0.0, 0.0, 0.1, StartMode::kRandom);
  random.place(3, 4, 5, 6);
  random.joystick.start_episode(0);
  EXPECT_NE(random.joystick.cursor_x[0], 3.0);
  EXPECT_NE(random.joystick.target_x[0], 5.0);

  OneLane cont(0.0, 0.0, 0.1, StartMode::kContinue);
  cont.place(3, 4, 5, 6);
  cont.lanes.done[0] = 0;
  cont.joystick.start_episode(0);  // horizon ended, target not reached: everything carries over
  EXPECT_EQ(cont.joystick.cursor_x[0], 3.0);
  EXPECT_EQ(cont.joystick.target_x[0], 5.0);
}

TEST(JoystickState, StaysOnTheScreenUnderHeavyExploration) {
  OneLane j(50.0, 0.0, 25.0, StartMode::kRandom);
  for (int k = 0; k < 5000; ++k) {
    j.step();
    ASSERT_GE(j.joystick.cursor_x[0], 0.0);
    ASSERT_LE(j.joystick.cursor_x[0], 70.0);
    ASSERT_GE(j.joystick.cursor_y[0], 0.0);
    ASSERT_LE(j.joystick.cursor_y[0], 70.0);
    ASSERT_GE(j.lanes.reward[0], -1e-9);
    ASSERT_LE(j.lanes.reward[0], 2.0 + 1e-9);
    ASSERT_TRUE(std::isfinite(j.lanes.agents[0].score(0, 0)));
  }
}

TEST(JoystickTwist, FieldsInterpolate) {
  OneLane j(10.0, 0.0);
  CellOptions& cell = j.study.cells[0];
  joystick_options(cell).twist_end_rad = deg(50.0);
  joystick_options(cell).twist_field = TwistField::kLinearX;
  j.joystick.start_run(0);  // the lane copies its cell's field at run start
  EXPECT_NEAR(j.joystick.twist_at(0, 0.0, 5.0), deg(10.0), 1e-15);
  EXPECT_NEAR(j.joystick.twist_at(0, 35.0, 5.0), deg(30.0), 1e-15);
  EXPECT_NEAR(j.joystick.twist_at(0, 70.0, 5.0), deg(50.0), 1e-15);
  joystick_options(cell).twist_field = TwistField::kVortex;
  j.joystick.start_run(0);
  EXPECT_NEAR(j.joystick.twist_at(0, 35.0, 35.0), deg(10.0), 1e-15);
  EXPECT_NEAR(j.joystick.twist_at(0, 70.0, 70.0), deg(50.0), 1e-12);
}

}  // namespace
}  // namespace hmco
