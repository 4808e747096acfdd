// Seesaw (engine/MODEL.md §6.2–§6.3): dynamics against the closed form, ζ, scores against finite differences,
// first-loop gradients against the slope of the mean return, the duo's independent estimators.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/scenarios/seesaw/seesaw.hpp"
#include "engine/scenarios/seesaw/seesaw_builders.hpp"
#include "engine/scenarios/seesaw/seesaw_dynamics.hpp"
#include "engine/scenarios/seesaw/seesaw_simulate.hpp"
#include "engine/scenarios/seesaw/seesaw_simulate.hpp"
#include "mean_se.hpp"
#include "record_compare.hpp"
#include "study_fixtures.hpp"

namespace hmco {
namespace {

// φ(t) of J φ̈ + K_d φ̇ + K_p φ = 0 from φ(0) = φ₀, φ̇(0) = 0.
double closed_form(double kp, double kd, double inertia, double phi0, double t) {
  const double w0 = std::sqrt(kp / inertia), zeta = kd / (2 * std::sqrt(kp * inertia));
  if (std::fabs(zeta - 1.0) < 1e-12) return phi0 * (1 + w0 * t) * std::exp(-w0 * t);
  if (zeta < 1.0) {
    const double wd = w0 * std::sqrt(1 - zeta * zeta);
    return phi0 * std::exp(-zeta * w0 * t) * (std::cos(wd * t) + zeta * w0 / wd * std::sin(wd * t));
  }
  const double s = w0 * std::sqrt(zeta * zeta - 1), r1 = -zeta * w0 + s, r2 = -zeta * w0 - s;
  return phi0 * (r1 * std::exp(r2 * t) - r2 * std::exp(r1 * t)) / (r1 - r2);
}

// Max |φ_k − φ(t_k)| over 3 s of the learning scenario's own step with exploration switched off.
double max_error(double kd, double dt) {
  CellOptions cell = testing::seesaw_cell(kd, 1e-300);  // √Σ = 1e-150: the action is its mean
  cell.learning.dt = dt;
  seesaw_options(cell).start = StartMode::kFixed;
  seesaw_options(cell).angle0 = 0.4;
  const Study study = testing::single_cell_study(cell, 1);
  Lanes lanes = make_lanes(study, 1);
  SeesawScenario seesaw(&lanes);
  lanes.agents[0].theta(0, 0) = kd;
  lanes.agents[0].sigma_sqrt[0] = std::sqrt(1e-300);
  seesaw.start_run(0);
  double worst = 0;
  const int steps = static_cast<int>(std::lround(3.0 / dt));
  for (int k = 1; k <= steps; ++k) {
    seesaw.step(0, 1);
    lanes.run_steps[0] += 1;
    worst = std::max(worst, std::fabs(seesaw.angle[0] - closed_form(10.0, kd, 1.0, 0.4, k * dt)));
  }
  return worst;
}

TEST(SeesawDynamics, MatchesTheClosedFormToFirstOrder) {
  const double critical = 2 * std::sqrt(10.0);
  for (double kd : {1.0, critical, 20.0}) {  // under-, critically and over-damped
    const double coarse = max_error(kd, 1.0 / 60), fine = max_error(kd, 1.0 / 120);
    EXPECT_LT(coarse, 0.05 * 0.4) << "kd = " << kd;
    EXPECT_NEAR(coarse / fine, 2.0, 0.25) << "error must halve with Δt (first order), kd = " << kd;
  }
}

TEST(SeesawDynamics, SimulateUsesTheSameIntegration) {
  CellOptions cell = testing::seesaw_cell();
  const SeesawRollout r = simulate_seesaw(cell, {2 * std::sqrt(10.0)}, 600, 0.3);
  ASSERT_EQ(r.angle.size(), 601u);
  for (std::size_t k = 0; k < r.angle.size(); k += 60)
    EXPECT_NEAR(r.angle[k], closed_form(10.0, 2 * std::sqrt(10.0), 1.0, 0.3, r.time[k]), 0.02);
  EXPECT_DOUBLE_EQ(r.zeta[1], 1.0);
}

TEST(SeesawZeta, OneExactlyAtCriticalDampingWhereTheRewardPeaks) {
  const double kp = 10.0, inertia = 1.0, critical = 2 * std::sqrt(kp * inertia);
  EXPECT_EQ(seesaw_damping_ratio(kp, critical, inertia), 1.0);
  EXPECT_EQ(seesaw_reward(1.0, 0.0), 0.0);
  for (double kd : {critical - 0.1, critical + 0.1})
    EXPECT_LT(seesaw_reward(seesaw_damping_ratio(kp, kd, inertia), 0.0), 0.0);
  EXPECT_LT(seesaw_reward(1.0, 0.01), 0.0);
  EXPECT_NEAR(seesaw_critical_kd(10.0, 0.0, 0.0, 1.0), 6.3245553, 1e-7);
  EXPECT_TRUE(std::isfinite(seesaw_damping_ratio(0.0, 1.0, 1.0)));  // K_p floored at 1e-9
}

// One step of a lone agent (no human), then the score it accumulated against a central finite
// difference of log π at the action it took, reconstructed from the change of ω.
TEST(SeesawScore, ActionAndGainExplorationMatchFiniteDifferences) {
  for (Exploration mode : {Exploration::kAction, Exploration::kGain}) {
    for (int trial = 0; trial < 20; ++trial) {
      CellOptions cell = testing::seesaw_cell();
      seesaw_options(cell).human_kp = 0.0;
      const double sigma = 0.5 + 0.1 * trial;
      cell.agents[0] = testing::seesaw_agent("machine", {1}, sigma, 3.0, 2.0 + trial, mode);
      const Study study = testing::single_cell_study(cell, 1, 100 + trial);
      Lanes lanes = make_lanes(study, 1);
      SeesawScenario seesaw(&lanes);
      lanes.agents[0].theta(0, 0) = cell.agents[0].init[0];
      lanes.agents[0].sigma[0] = sigma;
      lanes.agents[0].sigma_sqrt[0] = std::sqrt(sigma);
      seesaw.start_run(0);
      seesaw.rate[0] = 0.7 - 0.03 * trial;  // ω ≠ 0 so that k_d matters
      const double phi = seesaw.angle[0], omega = seesaw.rate[0];
      seesaw.step(0, 1);
      const double torque = (seesaw.rate[0] - omega) * 1.0 / cell.learning.dt;
      const double kd = cell.agents[0].init[0], kp = 3.0;
      double fd;
      const double h = 1e-5;
      if (mode == Exploration::kAction) {
        auto logpi = [&](double k) {
          const double mu = -kp * phi - k * omega;
          return -(torque - mu) * (torque - mu) / (2 * sigma) - 0.5 * std::log(2 * std::numbers::pi * sigma);
        };
        fd = (logpi(kd + h) - logpi(kd - h)) / (2 * h);
      } else {
        const double sampled_kd = -(torque + kp * phi) / omega;
        auto logpi = [&](double k) { return -(sampled_kd - k) * (sampled_kd - k) / (2 * sigma); };
        fd = (logpi(kd + h) - logpi(kd - h)) / (2 * h);
      }
      // The torque is reconstructed through (ω' − ω)/Δt: ~1e-13 relative rounding.
      EXPECT_NEAR(lanes.agents[0].score(0, 0), fd, 1e-6 * std::max(1.0, std::fabs(fd)))
          << (mode == Exploration::kAction ? "action" : "gain") << " trial " << trial;
    }
  }
}

using testing::mean_se;
using testing::MeanSe;

void first_loop(double kd, Exploration mode, int runs, int episodes, std::vector<double>* g, std::vector<double>* ret) {
  CellOptions cell = testing::seesaw_cell(kd, 1.0);
  cell.agents[0].exploration = mode;
  cell.learning.n_min = cell.learning.n_max = episodes;
  cell.learning.max_updates = 1;
  const Study study = testing::single_cell_study(cell, runs, 17);
  g->assign(runs, 0);
  ret->assign(runs, 0);
  for (const auto& [run, rec] : run_all(study, 0, 0)) {
    (*g)[run] = rec.grad[1];
    (*ret)[run] = rec.return_mean[1];
  }
}

// The likelihood-ratio gradient sees θ only through the sampled action. Under gain exploration ζ
// depends on the sample, so it estimates the full slope of E[G]; under action exploration the ζ
// term of the reward depends on k_d directly, and the estimator misses exactly its derivative,
// −∂/∂k_d (1 − ζ)² · Σ_k γ^k (engine/MODEL.md §6.2). Both are checked within 4 standard errors.
TEST(SeesawGradient, FirstLoopMatchesTheSlopeOfTheMeanReturn) {
  const int runs = 30, episodes = 1000;  // own-baseline bias ≈ 3/(N+2) = 0.3%
  const double h = 0.05, critical = 2 * std::sqrt(10.0), gamma = 0.95;
  const double discount_sum = (1 - std::pow(gamma, 120)) / (1 - gamma);
  for (Exploration mode : {Exploration::kGain, Exploration::kAction}) {
    for (double kd : {2.0, 12.0}) {
      std::vector<double> g, ret, unused, up, down, slope(runs);
      first_loop(kd, mode, runs, episodes, &g, &ret);
      first_loop(kd + h, mode, runs, episodes, &unused, &up);
      first_loop(kd - h, mode, runs, episodes, &unused, &down);
      for (int r = 0; r < runs; ++r) slope[r] = (up[r] - down[r]) / (2 * h);
      const MeanSe mg = mean_se(g), ms = mean_se(slope);
      double want = ms.mean;
      if (mode == Exploration::kAction) {
        const double zeta = kd / critical;  // = k_d / (2√(K_p J)), K_p = 10
        want -= 2 * (1 - zeta) / critical * discount_sum;  // d/dk_d of −(1−ζ)²·Σγ^k
      }
      EXPECT_NEAR(mg.mean, want, 4 * std::sqrt(mg.se * mg.se + ms.se * ms.se))
          << (mode == Exploration::kAction ? "action" : "gain") << " kd = " << kd;
    }
  }
}

Study duo_study(bool sync, double rel_tol, bool single_agent) {
  CellOptions c = testing::seesaw_cell();
  seesaw_options(c).human_kp = 0.0;
  c.learning.n_min = 10;
  c.learning.n_max = 40;
  c.learning.max_updates = 12;
  c.learning.grad_rel_tol = rel_tol;
  c.learning.sync = sync;
  c.agents.clear();
  if (single_agent) {
    c.agents.push_back(testing::seesaw_agent("m", {0, 1}, 1.0, 5.0, 2.0, Exploration::kGain));
  } else {
    c.agents.push_back(testing::seesaw_agent("m1", {0}, 1.0, 5.0, 0.0, Exploration::kGain));
    c.agents.push_back(testing::seesaw_agent("m2", {1}, 1.0, 0.0, 2.0, Exploration::kGain));
  }
  return testing::single_cell_study(c, 6, 3);
}

TEST(SeesawDuo, EachAgentsEstimatorIsWhatItComputesAlone) {
  // Gain exploration draws normals per learned gain in the order (kp, kd) either way, so one agent
  // learning both gains sees exactly the duo's episodes; every component's estimate is its own
  // (per-component baseline), so the traces must agree bit for bit when loops end together.
  for (bool sync : {false, true}) {
    const auto duo = run_all(duo_study(sync, 0.0, false), 1, 4);
    const auto alone = run_all(duo_study(sync, 0.0, true), 1, 4);
    for (const auto& [run, rec] : duo) {
      EXPECT_TRUE(same_bits(rec.theta, alone.at(run).theta)) << "run " << run;
      EXPECT_TRUE(same_bits(rec.grad, alone.at(run).grad));
    }
  }
}

TEST(SeesawDuo, SyncUpdatesBothAgentsOnTheSameEpisode) {
  // With an SE stop rule the agents' loops end at different episodes.
  const auto apart = run_all(duo_study(false, 0.5, false), 1, 4);
  const auto together = run_all(duo_study(true, 0.5, false), 1, 4);
  int lone_updates = 0;
  for (const auto& [run, rec] : apart)
    for (int row = 1; row < rec.rows; ++row) lone_updates += std::isnan(rec.grad[row * 2]) != std::isnan(rec.grad[row * 2 + 1]);
  EXPECT_GT(lone_updates, 0) << "without sync some updates should move one agent only";
  for (const auto& [run, rec] : together)
    for (int row = 1; row < rec.rows; ++row) {
      EXPECT_FALSE(std::isnan(rec.grad[row * 2])) << "run " << run << " row " << row;
      EXPECT_FALSE(std::isnan(rec.grad[row * 2 + 1])) << "run " << run << " row " << row;
    }
}

TEST(SeesawRunner, BatchedEqualsSerialBitForBit) {
  Study s = duo_study(false, 0.3, false);
  s.cells.push_back(s.cells[0]);
  s.cells[1].agents[1].exploration = Exploration::kAction;
  seesaw_options(s.cells[1]).human_noise = 0.5;
  seesaw_options(s.cells[1]).fall_angle = 0.45;
  s.cell_index = {{0}, {1}};
  check_batched_equals_serial(s);
  CellOptions human = testing::seesaw_cell();
  human.learning.max_updates = 8;
  check_batched_equals_serial(testing::single_cell_study(human, 7));
}

TEST(SeesawRunner, ZetaTraceIsTheMeanAppliedDampingRatio) {
  CellOptions cell = testing::seesaw_cell(4.0, 1e-12);  // no visible exploration
  cell.learning.max_updates = 1;
  cell.learning.n_max = 10;
  const Study study = testing::single_cell_study(cell, 1);
  const RunRecord r = run_single(study, 0);
  const int zeta = output_index(study, "zeta");
  ASSERT_GE(zeta, 0) << "the seesaw declares zeta";
  const std::vector<double>& z = r.outputs[static_cast<std::size_t>(zeta)];
  ASSERT_EQ(static_cast<int>(z.size()), r.rows);
  EXPECT_TRUE(std::isnan(z[0]));
  EXPECT_NEAR(z[1], 4.0 / (2 * std::sqrt(10.0)), 1e-12);
}

}  // namespace
}  // namespace hmco
