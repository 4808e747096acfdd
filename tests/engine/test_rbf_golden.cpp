// The rbf family's results as main computed them (dfb4406, before the kernels were reworked for
// speed): a hash of every run's θ, gradient, return and σ rows and step count, for dense and compact
// features, an SE rule that ends loops early, human noise and a twist field. A change that moves
// any bit of these studies fails here, at every ISA level (each level runs the same studies).
// Recompute the values only for a change that is meant to change results, and say so.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "engine/isa.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "record_compare.hpp"
#include "study_fixtures.hpp"

namespace hmco {
namespace {

// FNV-1a over a run's numbers, summed over runs (independent of the records' order).
std::uint64_t results_hash(const std::map<std::int64_t, RunRecord>& runs) {
  std::uint64_t sum = 0;
  for (const auto& [id, r] : runs) {
    std::uint64_t h = 1469598103934665603ULL;
    const auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 1099511628211ULL; };
    mix(static_cast<std::uint64_t>(id));
    mix(static_cast<std::uint64_t>(r.n_steps));
    for (const std::vector<double>* v : {&r.theta, &r.grad, &r.return_mean, &r.sigma, &r.theta_final})
      for (double x : *v) mix(std::bit_cast<std::uint64_t>(x));
    sum += h;
  }
  return sum;
}

struct GoldenCase {
  const char* name;
  int grid;
  double support;
  TwistField field;
  double noise_rad;
  double rel_tol, abs_tol;  // learning.grad_rel_tol, grad_abs_tol: the SE rule ends some loops early, not all
  std::uint64_t hash;  // main at dfb4406
};

Study golden_study(const GoldenCase& g) {
  CellOptions c = testing::joystick_cell(40.0, 0.0, g.grid);
  c.agents[0].rbf_support = g.support;
  joystick_options(c).start = StartMode::kRandom;
  joystick_options(c).human_noise_rad = g.noise_rad;
  joystick_options(c).twist_field = g.field;
  joystick_options(c).twist_end_rad = testing::deg(70.0);
  c.learning.n_min = 2;
  c.learning.n_max = 12;
  c.learning.grad_rel_tol = g.rel_tol;
  c.learning.grad_abs_tol = g.abs_tol;
  c.learning.max_updates = 6;
  return testing::single_cell_study(c, 12, 7);
}

TEST(RbfGolden, StudiesKeepTheBitsOfMain) {
  const GoldenCase cases[] = {
      {"dense n 6", 6, 0.0, TwistField::kUniform, 0.0, 3.0, 0.0, 0xaa03f0f770e922dbULL},
      {"dense n 32, noise, vortex", 32, 0.0, TwistField::kVortex, 0.05, 3.0, 0.002, 0x1f1f50508b441865ULL},
      {"compact n 16 R 2", 16, 2.0, TwistField::kUniform, 0.0, 30.0, 0.0, 0x163c60493c7273bfULL},
      {"compact n 64 R 3, noise, linear_x", 64, 3.0, TwistField::kLinearX, 0.05, 0.3, 0.00002, 0x4e89afa0bfa27aa4ULL},
  };
  const bool print = std::getenv("HMCO_PRINT_GOLDEN") != nullptr;
  for (const GoldenCase& g : cases) {
    const auto runs = run_all(golden_study(g), 1, 5);  // 5 lanes: blocks and refills
    const std::uint64_t h = results_hash(runs);
    int early = 0, loops = 0;  // loops the SE rule ended before n_max: its span-wise test decides both ways
    for (const auto& [id, r] : runs)
      for (std::size_t row = 1; row < r.loop_episodes.size(); ++row) {
        early += r.loop_episodes[row] < 12;
        ++loops;
      }
    if (print) std::printf("%s: %d of %d loops ended early\n", g.name, early, loops);
    EXPECT_GT(early, 0) << g.name;
    EXPECT_LT(early, loops) << g.name;
    if (print) std::printf("%s: 0x%016llxULL\n", g.name, static_cast<unsigned long long>(h));
    EXPECT_EQ(h, g.hash) << g.name << " at " << isa_name(active_isa());
  }
}

}  // namespace
}  // namespace hmco
