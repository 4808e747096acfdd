// The lockstep runner: Algorithm 3's statuses, and results bit-identical to a serial loop for any
// thread and lane count (engine/MODEL.md §2a, §5).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <mutex>

#include "engine/runner.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "record_compare.hpp"
#include "study_fixtures.hpp"

namespace hmco {
namespace {

// A small two-cell study (β = 10° and 130°), short loops, so every status path is exercised fast.
Study two_cell_study(int rbf_grid = 0, UpdateRule rule = UpdateRule::kLm, std::uint64_t seed = 5) {
  Study s;
  s.name = "runner";
  s.seed = seed;
  s.replicates = 9;
  for (double twist : {10.0, 130.0}) {
    CellOptions c = testing::joystick_cell(twist, 0.0, rbf_grid);
    joystick_options(c).start = twist < 100 ? StartMode::kFixed : StartMode::kContinue;
    c.learning.n_min = 5;
    c.learning.n_max = 12;
    c.learning.max_updates = 15;
    c.learning.update = rule;
    c.learning.theta_tol = 0.02;
    c.agents[0].sigma_decay = 0.97;
    s.cells.push_back(c);
    s.cell_index.push_back({static_cast<int>(s.cells.size()) - 1});
  }
  return s;
}

TEST(Runner, BatchedEqualsSerialBitForBit) { check_batched_equals_serial(two_cell_study()); }
TEST(Runner, BatchedEqualsSerialWithRbfPolicy) { check_batched_equals_serial(two_cell_study(2)); }
TEST(Runner, BatchedEqualsSerialWithNaturalGradient) {
  check_batched_equals_serial(two_cell_study(2, UpdateRule::kNatural));
}

TEST(Runner, DifferentSeedsGiveDifferentRuns) {
  const RunRecord a = run_single(two_cell_study(0, UpdateRule::kLm, 5), 3);
  const RunRecord b = run_single(two_cell_study(0, UpdateRule::kLm, 6), 3);
  EXPECT_FALSE(same_bits(a.theta, b.theta));
  const RunRecord c = run_single(two_cell_study(0, UpdateRule::kLm, 5), 4);
  EXPECT_FALSE(same_bits(a.theta, c.theta)) << "two replicates must not share a stream";
}

TEST(Runner, PairedStreamsShareNoiseAcrossCells) {
  Study s = two_cell_study();
  s.cells[1] = s.cells[0];  // identical cells: paired replicates must then be identical runs
  s.streams = Streams::kPaired;
  for (int j = 0; j < s.replicates; ++j) {
    RunRecord a = run_single(s, j), b = run_single(s, s.replicates + j);
    EXPECT_TRUE(same_bits(a.theta, b.theta)) << "replicate " << j;
  }
  s.streams = Streams::kIndependent;
  EXPECT_FALSE(same_bits(run_single(s, 0).theta, run_single(s, s.replicates).theta));
}

TEST(Runner, TraceShapesAndPadding) {
  const Study s = two_cell_study();
  const RunRecord r = run_single(s, 0);
  const int p = s.num_params();
  EXPECT_EQ(r.rows, r.n_updates + 1);
  EXPECT_EQ(r.theta.size(), static_cast<std::size_t>(r.rows * p));
  EXPECT_EQ(r.grad.size(), r.theta.size());
  EXPECT_TRUE(std::isnan(r.grad[0]));
  EXPECT_TRUE(std::isnan(r.return_mean[0]));
  EXPECT_EQ(r.loop_episodes[0], 0);
  EXPECT_EQ(r.theta[0], s.cells[0].agents[0].init[0]);
  for (int row = 1; row < r.rows; ++row) {
    EXPECT_TRUE(std::isfinite(r.grad[row * p]));
    EXPECT_GE(r.loop_episodes[row], 5);
    EXPECT_LE(r.loop_episodes[row], 12);
    EXPECT_NEAR(r.sigma[row], std::max(1e-3, r.sigma[row - 1] * 0.97), 1e-15);
  }
  EXPECT_EQ(r.theta_final[0], r.theta[(r.rows - 1) * p]);
}

CellOptions short_cell() {
  CellOptions c = testing::joystick_cell(50.0);
  c.learning.n_min = 3;
  c.learning.n_max = 10;
  c.learning.max_updates = 7;
  return c;
}

TEST(RunnerStatus, MaxUpdates) {
  CellOptions c = short_cell();
  c.learning.theta_tol = 1e-12;
  const RunRecord r = run_single(testing::single_cell_study(c, 1), 0);
  EXPECT_EQ(r.status, Status::kMaxUpdates);
  EXPECT_EQ(r.n_updates, 7);
}

TEST(RunnerStatus, ConvergedAfterPatienceCalmUpdates) {
  CellOptions c = short_cell();
  c.learning.theta_tol = 1e9;  // every step counts as calm
  c.learning.patience = 3;
  const RunRecord r = run_single(testing::single_cell_study(c, 1), 0);
  EXPECT_EQ(r.status, Status::kConverged);
  EXPECT_EQ(r.n_updates, 3);
}

TEST(RunnerStatus, UpdateOnNmaxBothWays) {
  CellOptions c = short_cell();
  c.learning.grad_rel_tol = 0.0;  // the gradient never counts as converged
  c.learning.grad_abs_tol = 0.0;
  c.learning.max_episodes = 95;
  c.learning.update_on_nmax = true;  // engine default: update with the n_max estimate
  const RunRecord updating = run_single(testing::single_cell_study(c, 1), 0);
  EXPECT_EQ(updating.status, Status::kMaxUpdates);
  EXPECT_EQ(updating.n_updates, 7);
  EXPECT_EQ(updating.n_episodes, 70);
  EXPECT_EQ(updating.n_skipped, 0);
  c.learning.update_on_nmax = false;  // thesis-literal: discard the loop, bounded by the budget
  const RunRecord skipping = run_single(testing::single_cell_study(c, 1), 0);
  EXPECT_EQ(skipping.status, Status::kBudget);
  EXPECT_EQ(skipping.n_updates, 0);
  EXPECT_EQ(skipping.n_episodes, 95);
  EXPECT_EQ(skipping.n_skipped, 9);
  EXPECT_EQ(skipping.theta_final[0], c.agents[0].init[0]);
}

TEST(RunnerStatus, ConvergedGradientEndsTheLoopEarly) {
  CellOptions c = short_cell();
  c.learning.grad_abs_tol = 1e9;  // converged as soon as N = n_min
  const RunRecord r = run_single(testing::single_cell_study(c, 1), 0);
  for (int row = 1; row < r.rows; ++row) EXPECT_EQ(r.loop_episodes[row], 3);
}

TEST(RunnerStatus, DivergedRunKeepsItsFiniteTrace) {
  CellOptions c = short_cell();
  c.learning.alpha0 = 1e6;
  c.learning.alpha_schedule = AlphaSchedule::kConstant;
  c.learning.theta_abs_max = 1e4;
  const RunRecord r = run_single(testing::single_cell_study(c, 1), 0);
  EXPECT_EQ(r.status, Status::kDiverged);
  EXPECT_LT(r.n_updates, 7);
  for (double v : r.theta) EXPECT_TRUE(std::isfinite(v));
  for (double v : r.theta_final) EXPECT_LE(std::fabs(v), 1e4);
}

TEST(RunnerStatus, BoxProjectionHolds) {
  CellOptions c = short_cell();
  c.agents[0].lower[0] = -0.1;
  c.agents[0].upper[0] = 0.2;
  const RunRecord r = run_single(testing::single_cell_study(c, 1), 0);
  for (double v : r.theta) {
    EXPECT_GE(v, -0.1);
    EXPECT_LE(v, 0.2);
  }
}

TEST(Runner, StopFlagDropsRunsInFlight) {
  const Study s = two_cell_study();
  std::vector<std::int64_t> ids(s.num_runs());
  for (std::int64_t r = 0; r < s.num_runs(); ++r) ids[r] = r;
  std::atomic<bool> stop{true};
  EngineSummary summary;
  int seen = 0;
  run_study(s, ids, EngineOptions{1, 4}, [&](RunRecord&&) { ++seen; }, &stop, &summary);
  EXPECT_EQ(seen, 0);
  EXPECT_TRUE(summary.interrupted);
}

// Default lanes: 256 per thread, fewer for a dense rbf policy so a block's n×n state stays within
// 384 KiB (8 bytes × (2n² + 32n) per lane), for compact features 8 bytes × 7n² (W, z, five loop sums),
// at least 8 and a multiple of 8.
TEST(Runner, DefaultLanesShrinkForLargeRbfPolicies) {
  const auto lanes = [](int grid, double support) {
    Study s = two_cell_study(grid);
    for (CellOptions& c : s.cells) c.agents[0].rbf_support = support;
    return default_lanes_per_thread(s);
  };
  EXPECT_EQ(default_lanes_per_thread(two_cell_study()), 256);  // rotation
  EXPECT_EQ(lanes(1, 0.0), 256);
  EXPECT_EQ(lanes(4, 0.0), 256);                                // 8·(32 + 128) = 1280 B per lane
  EXPECT_EQ(lanes(16, 0.0), 48);                                // 8·(512 + 512) = 8 KiB per lane
  EXPECT_EQ(lanes(32, 0.0), 16);                                // 8·(2048 + 1024) = 24 KiB → 16
  EXPECT_EQ(lanes(64, 0.0), 8);                                 // 80 KiB → 4, raised to one vector
  EXPECT_EQ(lanes(4, 3.0), 256);                                // compact: 8·7·16 = 896 B per lane
  EXPECT_EQ(lanes(16, 3.0), 24);                                // 14 KiB per lane → 27 → 24
  EXPECT_EQ(lanes(32, 3.0), 8);                                 // 56 KiB → 6, raised to one vector
  for (int grid = 1; grid <= 64; ++grid) {
    const int l = lanes(grid, 0.0);
    EXPECT_EQ(l % 8, 0) << grid;
    EXPECT_GE(l, 8) << grid;
    EXPECT_LE(l, 256) << grid;
    const std::int64_t lane_bytes = 8LL * (2LL * grid * grid + 32LL * grid);
    if (l > 8) {
      EXPECT_LE(l * lane_bytes, 384 * 1024) << grid;
    }
    if (l < 256) {
      EXPECT_GT((l + 8) * lane_bytes, 384 * 1024) << grid;  // the largest such multiple of 8
    }
  }
  // run_study uses it when no lanes are asked for, and an explicit count wins.
  Study s = two_cell_study(32);
  std::vector<std::int64_t> ids(s.num_runs());
  for (std::int64_t r = 0; r < s.num_runs(); ++r) ids[r] = r;
  std::atomic<bool> stop{true};
  EngineSummary summary;
  run_study(s, ids, EngineOptions{1, 0}, [](RunRecord&&) {}, &stop, &summary);
  EXPECT_EQ(summary.lanes_used, 16);
  run_study(s, ids, EngineOptions{1, 18}, [](RunRecord&&) {}, &stop, &summary);
  EXPECT_EQ(summary.lanes_used, 18);
}

}  // namespace
}  // namespace hmco
