// The seesaw's adapting human (engine/MODEL.md §6.4, engine/scenarios/seesaw/seesaw_human.hpp): the
// per-episode update against a hand recursion over the simulated angles, the trace it leaves in the
// run record, and a human that cannot change (f = 1, g = 0) leaving every result bit-identical.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/runner.hpp"
#include "engine/scenarios/seesaw/seesaw.hpp"
#include "engine/scenarios/seesaw/seesaw_human.hpp"
#include "tests/engine/record_compare.hpp"
#include "tests/engine/study_fixtures.hpp"

namespace hmco {
namespace {

SeesawHumanOptions adapting(double f, double g, double lo = 0.0, double hi = 1000.0) {
  SeesawHumanOptions h;
  h.adapt = HumanAdapt::kErrorEffort;
  h.retention = f;
  h.rate = g;
  h.kp_min = lo;
  h.kp_max = hi;
  return h;
}

TEST(SeesawHuman, UpdateFollowsTheHandRecursionOverTheSimulatedAngles) {
  // Drive the scenario by hand: episodes of K steps from a fixed start, the human updated after each.
  CellOptions cell = testing::seesaw_cell(2.0, 1e-300);  // √Σ = 1e-150: the action is its mean
  seesaw_options(cell).start = StartMode::kFixed;
  seesaw_options(cell).angle0 = 0.4;
  cell.registered.set(adapting(0.9, 7.0, 2.0, 11.0));
  const Study study = testing::single_cell_study(cell, 1);
  Lanes lanes = make_lanes(study, 1);
  SeesawScenario seesaw(&lanes);
  lanes.cell[0] = &study.cells[0];
  lanes.agents[0].theta(0, 0) = 2.0;
  lanes.agents[0].sigma_sqrt[0] = std::sqrt(1e-300);
  seesaw.start_run(0);
  double kp = 10.0;
  EXPECT_EQ(seesaw.output_state(SeesawScenario::kHumanKpState, 0), kp);
  for (int episode = 0; episode < 30; ++episode) {
    const int K = 20 + 7 * episode % 50;
    double sum = 0.0;
    lanes.episode_steps[0] = 0;
    for (int k = 0; k < K; ++k) {
      seesaw.step(0, 1);
      lanes.run_steps[0] += 1;
      lanes.episode_steps[0] += 1;
      sum += std::fabs(seesaw.angle[0]);
    }
    seesaw.end_episode(0);
    kp = std::min(11.0, std::max(2.0, 0.9 * kp + 7.0 * (sum / K)));  // k ← clamp(f k + g E_n)
    EXPECT_DOUBLE_EQ(seesaw.output_state(SeesawScenario::kHumanKpState, 0), kp) << "episode " << episode;
    EXPECT_DOUBLE_EQ(seesaw.human_kp[0], kp);
    seesaw.start_episode(0);
  }
}

TEST(SeesawHuman, UpdateClampsToItsBox) {
  const SeesawHumanOptions h = adapting(0.5, 10.0, 2.0, 11.0);
  EXPECT_EQ(adapt_human_kp(h, 10.0, 0.1), 6.0);   // 0.5·10 + 10·0.1
  EXPECT_EQ(adapt_human_kp(h, 2.0, 0.0), 2.0);    // 1 → clamped up
  EXPECT_EQ(adapt_human_kp(h, 10.0, 1.0), 11.0);  // 15 → clamped down
}

TEST(SeesawHuman, FixedHumanHasNoStateAndTheRecordNoHumanTrace) {
  const Study study = testing::single_cell_study(testing::seesaw_cell(), 3);
  EXPECT_EQ(output_index(study, "human_kp"), -1) << "no adapting human: the file has no human_kp";
  EXPECT_EQ(output_index(study, "human_kp_final"), -1);
  for (const auto& [run, rec] : run_all(study, 1, 2)) ASSERT_EQ(rec.outputs.size(), 1u) << "zeta only";
}

Study learning_study(const SeesawHumanOptions* human) {
  CellOptions c = testing::seesaw_cell();
  c.learning.n_max = 20;
  c.learning.max_updates = 8;
  if (human) c.registered.set(*human);
  return testing::single_cell_study(c, 6, 11);
}

TEST(SeesawHuman, AHumanThatCannotChangeLeavesEveryResultBitIdentical) {
  // f = 1, g = 0: k_ph ← 1·k_ph + 0·E = k_ph exactly, so the adaptation path runs and changes nothing.
  const SeesawHumanOptions frozen = adapting(1.0, 0.0);
  const Study fixed_study = learning_study(nullptr), still_study = learning_study(&frozen);
  const auto fixed = run_all(fixed_study, 1, 4);
  const auto still = run_all(still_study, 2, 3);
  for (const auto& [run, rec] : fixed) {
    const RunRecord& s = still.at(run);
    expect_identical(rec, s);
    EXPECT_TRUE(output_of(rec, fixed_study, "human_kp").empty());
    const std::vector<double> kp = output_of(s, still_study, "human_kp");
    ASSERT_EQ(static_cast<int>(kp.size()), s.rows);
    for (double k : kp) EXPECT_EQ(k, 10.0);
    EXPECT_EQ(final_of(s, still_study, "human_kp_final"), 10.0);
  }
}

TEST(SeesawHuman, TraceHoldsTheHumanAfterEveryUpdateAndBatchedEqualsSerial) {
  const SeesawHumanOptions h = adapting(0.95, 5.0);
  const Study study = learning_study(&h);
  check_batched_equals_serial(study);
  for (const auto& [run, rec] : run_all(study, 1, 4)) {
    const std::vector<double> kp = output_of(rec, study, "human_kp");
    ASSERT_EQ(static_cast<int>(kp.size()), rec.rows) << run;
    EXPECT_EQ(kp[0], 10.0);
    for (double k : kp) EXPECT_TRUE(k >= 0.0 && k <= 1000.0);
    const double last = final_of(rec, study, "human_kp_final");
    EXPECT_TRUE(std::isfinite(last));
    // The human moves: from 10 towards g·E/(1 − f) every episode.
    EXPECT_NE(last, 10.0);
  }
}

}  // namespace
}  // namespace hmco
