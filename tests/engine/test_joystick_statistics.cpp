// Statistical checks of the joystick against closed forms, with tolerances from standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/runner.hpp"
#include "engine/scenarios/joystick/joystick.hpp"
#include "mean_se.hpp"
#include "study_fixtures.hpp"

namespace hmco {
namespace {

using testing::deg;

using testing::mean_se;
using testing::MeanSe;

// E[1 + cos ψ], ψ the angle between a = R(−δ)d + √Σ ε and d, by a product midpoint rule over
// ε ∈ [−8, 8]² (the integrand is bounded and smooth; the truncated mass is < 1e-14).
double expected_one_step_reward(double delta, double sigma) {
  const double sd = std::sqrt(sigma), h = 0.005, lim = 8.0;
  const double mx = std::cos(delta), my = -std::sin(delta);
  double total = 0, mass = 0;
  for (double e1 = -lim + h / 2; e1 < lim; e1 += h) {
    const double w1 = std::exp(-0.5 * e1 * e1);
    for (double e2 = -lim + h / 2; e2 < lim; e2 += h) {
      const double w = w1 * std::exp(-0.5 * e2 * e2);
      const double ax = mx + sd * e1, ay = my + sd * e2;
      total += w * (1.0 + ax / std::sqrt(ax * ax + ay * ay));
      mass += w;
    }
  }
  return total / mass;
}

TEST(JoystickStatistics, MeanOneStepRewardMatchesQuadrature) {
  const double sigma = 0.1;
  for (double delta_deg : {0.0, 30.0, 90.0, 150.0}) {
    CellOptions cell = testing::joystick_cell(25.0, 25.0 + delta_deg);
    joystick_options(cell).screen = 1e6;  // walls far away
    joystick_options(cell).start_x = joystick_options(cell).start_y = 5e5;
    cell.learning.dt = 1e-6;     // the step is a tangent: r → 1 + cos ψ
    cell.agents[0].sigma = sigma;
    const Study study = testing::single_cell_study(cell, 1);
    const int n = 60000;
    Lanes lanes = make_lanes(study, n);
    JoystickScenario joystick(&lanes);
    for (int lane = 0; lane < n; ++lane) {
      lanes.stream_id[lane] = lane;
      lanes.active[lane] = 1;
      lanes.agents[0].theta(lane, 0) = cell.agents[0].init[0];
      lanes.agents[0].sigma[lane] = sigma;
      lanes.agents[0].sigma_sqrt[lane] = std::sqrt(sigma);
      joystick.start_run(lane);
    }
    joystick.step(0, n);
    const std::vector<double> r(lanes.reward.data(), lanes.reward.data() + n);
    const MeanSe m = mean_se(r);
    const double want = expected_one_step_reward(deg(delta_deg), sigma);
    EXPECT_NEAR(m.mean, want, 4 * m.se) << "δ = " << delta_deg << "°, se " << m.se;
  }
}

// Runs of the thesis' joystick whose only loop has N episodes at θ₀ = β + δ; returns the first
// loop's gradient and mean return per run.
void first_loop(double delta_deg, int runs, int episodes, std::vector<double>* grads, std::vector<double>* returns) {
  CellOptions cell = testing::joystick_cell(10.0, 10.0 + delta_deg);
  cell.learning.n_min = cell.learning.n_max = episodes;
  cell.learning.max_updates = 1;
  Study study = testing::single_cell_study(cell, runs, 99);
  std::vector<std::int64_t> ids(runs);
  for (int r = 0; r < runs; ++r) ids[r] = r;
  grads->assign(runs, 0.0);
  returns->assign(runs, 0.0);
  EngineSummary summary;
  run_study(study, ids, EngineOptions{}, [&](RunRecord&& rec) {
    (*grads)[rec.spec.run] = rec.grad[1];
    (*returns)[rec.spec.run] = rec.return_mean[1];
  }, nullptr, &summary);
}

TEST(JoystickStatistics, FirstLoopGradientMatchesFiniteDifferenceOfTheMeanReturn) {
  // N = 2000 episodes per loop makes the own-baseline bias (≈ 3/(N+2), engine/MODEL.md §3) 0.15%, far below
  // the standard errors; runs share streams across θ₀ ± h (common random numbers).
  const int runs = 40, episodes = 2000;
  const double h = 0.05;
  for (double delta_deg : {-40.0, 30.0}) {
    std::vector<double> g, ret, unused, up, down;
    first_loop(delta_deg, runs, episodes, &g, &ret);
    first_loop(delta_deg + h * 180.0 / std::numbers::pi, runs, episodes, &unused, &up);
    first_loop(delta_deg - h * 180.0 / std::numbers::pi, runs, episodes, &unused, &down);
    std::vector<double> slope(runs);
    for (int r = 0; r < runs; ++r) slope[r] = (up[r] - down[r]) / (2 * h);
    const MeanSe mg = mean_se(g), ms = mean_se(slope);
    const double tol = 4 * std::sqrt(mg.se * mg.se + ms.se * ms.se);
    EXPECT_NEAR(mg.mean, ms.mean, tol) << "δ = " << delta_deg;
    // Gradient ascent pulls θ towards β: the sign of −(θ − β), clearly resolved.
    EXPECT_LT(mg.mean * delta_deg, 0.0);
    EXPECT_GT(std::fabs(mg.mean), 4 * mg.se);
  }
}

}  // namespace
}  // namespace hmco
