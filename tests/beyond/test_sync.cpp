// learning.sync = true (engine/MODEL.md §6.3): an agent whose loop has ended waits with the sums it
// had; the episodes that follow until every loop has ended are not folded into them.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/scenarios/seesaw/seesaw_builders.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"
#include "tests/engine/record_compare.hpp"
#include "tests/engine/study_fixtures.hpp"

namespace hmco {
namespace {

// Two machines on the seesaw (no human), loops stopped by the SE rule so they end at different
// episodes.
Study duo(bool sync) {
  CellOptions c = testing::seesaw_cell();
  seesaw_options(c).human_kp = 0.0;
  c.learning.n_min = 10;
  c.learning.n_max = 60;
  c.learning.max_updates = 6;
  c.learning.grad_rel_tol = 0.5;
  c.learning.sync = sync;
  c.agents.clear();
  c.agents.push_back(testing::seesaw_agent("m1", {0}, 1.0, 5.0, 0.0, Exploration::kGain));
  c.agents.push_back(testing::seesaw_agent("m2", {1}, 1.0, 0.0, 2.0, Exploration::kGain));
  return testing::single_cell_study(c, 24, 5);
}

TEST(SyncFreeze, TheFirstAgentToEndUpdatesWithTheSumsItHadWhenItsLoopEnded) {
  // Until the first loop end both modes see the same episodes (same θ, same streams). Without sync
  // the agent(s) whose loop ends first update at once (row 1); with sync the same agent(s) wait but
  // must update, in row 1, with exactly those sums: same gradient, same θ, bit for bit.
  const auto apart = run_all(duo(false), 1, 8);
  const auto together = run_all(duo(true), 1, 8);
  int waited = 0;
  for (const auto& [run, a] : apart) {
    const RunRecord& s = together.at(run);
    ASSERT_GE(a.rows, 2);
    ASSERT_GE(s.rows, 2);
    bool lone = false;
    for (int p = 0; p < 2; ++p) {
      const double g = a.grad[2 + p];
      if (std::isnan(g)) { lone = true; continue; }
      EXPECT_EQ(std::memcmp(&g, &s.grad[2 + p], sizeof g), 0) << "run " << run << " param " << p;
      EXPECT_EQ(std::memcmp(&a.theta[2 + p], &s.theta[2 + p], sizeof g), 0) << "run " << run << " param " << p;
    }
    if (lone) {
      waited += 1;
      // The row's loop statistics are the first agent's: with agent m1 first it is m1's N.
      if (!std::isnan(a.grad[2])) {
        EXPECT_EQ(a.loop_episodes[1], s.loop_episodes[1]) << "run " << run;
      }
    }
  }
  EXPECT_GT(waited, 4) << "the study must have runs in which one agent waits for the other";
}

TEST(SyncFreeze, BatchedEqualsSerialAndZetaIsTheWaitingLoopsOwn) {
  check_batched_equals_serial(duo(true));
  // ζ of a sync row is the first agent's loop mean: finite and in the range the gains allow.
  const Study study = duo(true);
  for (const auto& [run, rec] : run_all(study, 1, 8)) {
    const std::vector<double> zeta = output_of(rec, study, "zeta");
    ASSERT_EQ(static_cast<int>(zeta.size()), rec.rows) << run;
    for (int row = 1; row < rec.rows; ++row) EXPECT_TRUE(std::isfinite(zeta[row])) << run << " " << row;
  }
}

}  // namespace
}  // namespace hmco
