#pragma once
// One joystick lane with its own one-run study, for tests that drive JoystickScenario directly
// (tests/engine/test_joystick.cpp, tests/beyond/): the lane holds run 0 with θ and Σ as given.
#include <cmath>

#include "engine/lanes.hpp"
#include "engine/scenarios/joystick/joystick.hpp"
#include "tests/engine/study_fixtures.hpp"

namespace hmco::testing {

struct OneJoystickLane {
  OneJoystickLane(const CellOptions& cell, double theta, double sigma)
      : study(testing::single_cell_study(cell, 1)), lanes(make_lanes(study, 1)), joystick(&lanes) {
    lanes.cell[0] = &study.cells[0];
    lanes.active[0] = 1;
    lanes.agents[0].theta(0, 0) = theta;
    lanes.agents[0].sigma[0] = sigma;
    lanes.agents[0].sigma_sqrt[0] = std::sqrt(sigma);
    joystick.start_run(0);
  }
  // Cursor p and target q [units].
  void place(double px, double py, double qx, double qy) {
    joystick.cursor_x[0] = px;
    joystick.cursor_y[0] = py;
    joystick.target_x[0] = qx;
    joystick.target_y[0] = qy;
  }
  // One environment step, as the runner takes it (the draw position advances).
  void step() {
    joystick.step(0, 1);
    lanes.run_steps[0] += 1;
  }
  // The runner's side of update t: the lane's update count, then the scenario's policy_changed.
  void after_update(int t) {
    lanes.agents[0].updates[0] = t;
    joystick.policy_changed(0);
  }

  Study study;
  Lanes lanes;
  JoystickScenario joystick;
};

}  // namespace hmco::testing
