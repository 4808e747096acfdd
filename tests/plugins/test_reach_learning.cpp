// The reach example (examples/scenarios/reach) learns as the built-ins do: its first-loop gradient
// estimate against the finite-difference slope of the mean return (common random numbers: θ ± h
// see the same draws), within standard errors; and, over its shipped study, the machine's learned
// assistance beats the human alone and grows with the human's delay (its README's claim).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/study_builders.hpp"
#include "tests/engine/mean_se.hpp"
#include "tests/engine/record_compare.hpp"
#include "tests/plugins/reach_linked.hpp"

namespace hmco::testing {
namespace {

struct FirstLoop {
  std::vector<double> grad[2], mean_return;
};

// `runs` runs of one loop of `episodes` episodes from θ = (k, b): each run's gradient estimate and
// mean return.
FirstLoop first_loop(const CellOptions& base, double k, double b, int runs, int episodes) {
  CellOptions c = base;
  c.agents[0].init = {k, b};
  c.learning.n_min = c.learning.n_max = episodes;
  c.learning.max_updates = 1;
  FirstLoop out;
  out.grad[0].assign(runs, 0);
  out.grad[1].assign(runs, 0);
  out.mean_return.assign(runs, 0);
  for (const auto& [run, rec] : run_all(single_cell_study(c, runs, 17, "reach"), 0, 0)) {
    out.grad[0][run] = rec.grad[2 + 0];  // row 1, the first update
    out.grad[1][run] = rec.grad[2 + 1];
    out.mean_return[run] = rec.return_mean[1];
  }
  return out;
}

// The likelihood-ratio estimate sees θ only through the drawn gains, and the reward depends on θ
// only through them too, so its mean is the slope of E[G] (its own-baseline bias ≈ 3/(N + 2) =
// 0.3% at N = 1000 episodes). Checked within 4 standard errors at three θ: where the human is
// alone, near the optimum, and past it.
TEST(ReachGradient, FirstLoopMatchesTheSlopeOfTheMeanReturn) {
  const CellOptions cell = reach_study({"sweep.\"scenario.human_delay\"=[0.1]"}).cells[0];  // noise, random targets
  const int runs = 30, episodes = 1000;
  const double h = 0.02;
  for (auto [k, b] : {std::pair{0.0, 0.0}, std::pair{1.2, 0.45}, std::pair{2.5, 1.0}}) {
    const FirstLoop at = first_loop(cell, k, b, runs, episodes);
    for (int i = 0; i < 2; ++i) {
      const FirstLoop up = first_loop(cell, k + (i == 0 ? h : 0), b + (i == 1 ? h : 0), runs, episodes);
      const FirstLoop down = first_loop(cell, k - (i == 0 ? h : 0), b - (i == 1 ? h : 0), runs, episodes);
      std::vector<double> slope(runs);
      for (int r = 0; r < runs; ++r) slope[r] = (up.mean_return[r] - down.mean_return[r]) / (2 * h);
      const MeanSe g = mean_se(at.grad[i]), s = mean_se(slope);
      EXPECT_NEAR(g.mean, s.mean, 4 * std::sqrt(g.se * g.se + s.se * s.se))
          << "θ = (" << k << ", " << b << "), gain " << i << ": estimate " << g.mean << " ± " << g.se << ", slope "
          << s.mean << " ± " << s.se;
      if (k == 0.0 && i == 1) {
        EXPECT_GT(g.mean, 8 * g.se) << "the slope along the damping is clearly positive there";
      }
    }
  }
}

// README.md: the machine learns more damping the longer the human's delay, and its assistance
// beats the human alone. Paired streams: the cells see the same noise per replicate, so the
// differences are paired by replicate.
TEST(ReachLearning, AssistanceBeatsTheHumanAloneAndGrowsWithTheDelay) {
  const Study study = reach_study();  // the shipped study: delays 0.05, 0.1, 0.15 s × 16 replicates
  const auto records = run_all(study, 0, 0);
  const int replicates = study.replicates;
  std::vector<double> gain[3], damping_rise;
  for (const auto& [run, rec] : records) {
    ASSERT_NE(rec.status, Status::kDiverged) << "run " << run;
    const int cell = static_cast<int>(run / replicates);
    gain[cell].push_back(rec.return_mean[rec.n_updates] - rec.return_mean[1]);  // last loop − first loop (θ = 0)
  }
  for (int r = 0; r < replicates; ++r)
    damping_rise.push_back(records.at(2 * replicates + r).theta_final[1] - records.at(r).theta_final[1]);
  for (int c = 0; c < 3; ++c) {
    const MeanSe m = mean_se(gain[c]);
    EXPECT_GT(m.mean, 4 * m.se) << "cell " << c << ": the return rises by " << m.mean << " ± " << m.se;
  }
  const MeanSe rise = mean_se(damping_rise);
  EXPECT_GT(rise.mean, 4 * rise.se) << "learned b_m at 0.15 s − at 0.05 s: " << rise.mean << " ± " << rise.se;
}

}  // namespace
}  // namespace hmco::testing
