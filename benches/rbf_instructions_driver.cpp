// One joystick rbf study run once, for instruction counts (valgrind --tool=callgrind
// --toggle-collect='hmco::run_study*'): wall time means nothing on a shared machine, Ir per env-step
// does. Same cells as bench_rbf (thesis settings, kLoopEpisodes-long loops unless given).
// Usage: rbf_instructions_driver GRID SUPPORT [LANES=256] [RUNS=512] [UPDATES=4] [EPISODES=10] [N_MIN=EPISODES]
// [REL_TOL] [FEATURES=exact|recurrence] (EPISODES is n_max; an N_MIN below it and a loose REL_TOL let the SE rule end loops early.)
// Prints env_steps, so Ir / env_steps is the cost of a step (updates and set-up amortised), and
// `bits`, a hash of every run's θ, gradient, return and σ rows and step count: two builds that
// print the same bits computed the same results (checked before/after a change of the kernels).
#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "benches/bench_common.hpp"

int main(int argc, char** argv) {
  using namespace hmco;
  using namespace hmco::bench;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s GRID SUPPORT [LANES] [RUNS] [UPDATES] [EPISODES] [N_MIN] [REL_TOL] [FEATURES]\n", argv[0]);
    return 2;
  }
  const int grid = std::atoi(argv[1]);
  const double support = std::atof(argv[2]);
  const int lanes = argc > 3 ? std::atoi(argv[3]) : 256;
  const int runs = argc > 4 ? std::atoi(argv[4]) : 512;
  const int updates = argc > 5 ? std::atoi(argv[5]) : 4;
  const int episodes = argc > 6 ? std::atoi(argv[6]) : kLoopEpisodes;
  const int n_min = argc > 7 ? std::atoi(argv[7]) : episodes;
  CellOptions c = joystick_cell(updates, grid);
  c.learning.n_max = episodes;
  c.learning.n_min = n_min;
  if (argc > 8) c.learning.grad_rel_tol = std::atof(argv[8]);
  if (argc > 9 && std::string(argv[9]) == "recurrence") c.agents[0].rbf_features = RbfFeatures::kRecurrence;
  if (grid > 0) c.agents[0].rbf_support = support;
  const Study study = single_cell_study(c, runs);
  std::uint64_t bits = 0;  // Σ over runs of an FNV-1a hash of the run's numbers: independent of record order
  const auto hash_run = [](const RunRecord& r) {
    std::uint64_t h = 1469598103934665603ULL;
    const auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 1099511628211ULL; };
    mix(static_cast<std::uint64_t>(r.spec.run));
    mix(static_cast<std::uint64_t>(r.n_steps));
    for (const std::vector<double>* v : {&r.theta, &r.grad, &r.return_mean, &r.sigma, &r.theta_final})
      for (double x : *v) mix(std::bit_cast<std::uint64_t>(x));
    return h;
  };
  EngineSummary s;
  run_study(study, all_runs(study), EngineOptions{1, lanes}, [&](RunRecord&& r) { bits += hash_run(r); }, nullptr, &s);
  std::printf("env_steps %lld\nbits %016llx\n", static_cast<long long>(s.env_steps),
              static_cast<unsigned long long>(bits));
  return 0;
}
