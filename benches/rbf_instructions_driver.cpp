// One joystick rbf study run once, for instruction counts (valgrind --tool=callgrind
// --toggle-collect='hmco::run_study*'): wall time means nothing on a shared machine, Ir per env-step
// does. Same cells as bench_rbf (thesis settings, kLoopEpisodes-long loops unless given).
// Usage: rbf_instructions_driver GRID SUPPORT [LANES=256] [RUNS=512] [UPDATES=4] [EPISODES=10]
// Prints env_steps, so Ir / env_steps is the cost of a step (updates and set-up amortised).
#include <cstdio>
#include <cstdlib>

#include "benches/bench_common.hpp"

int main(int argc, char** argv) {
  using namespace hmco;
  using namespace hmco::bench;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s GRID SUPPORT [LANES] [RUNS] [UPDATES] [EPISODES]\n", argv[0]);
    return 2;
  }
  const int grid = std::atoi(argv[1]);
  const double support = std::atof(argv[2]);
  const int lanes = argc > 3 ? std::atoi(argv[3]) : 256;
  const int runs = argc > 4 ? std::atoi(argv[4]) : 512;
  const int updates = argc > 5 ? std::atoi(argv[5]) : 4;
  const int episodes = argc > 6 ? std::atoi(argv[6]) : kLoopEpisodes;
  CellOptions c = joystick_cell(updates, grid);
  c.learning.n_min = c.learning.n_max = episodes;
  if (grid > 0) c.agents[0].rbf_support = support;
  const Study study = single_cell_study(c, runs);
  const EngineSummary s = run_discarding(study, all_runs(study), 1, lanes);
  std::printf("env_steps %lld\n", static_cast<long long>(s.env_steps));
  return 0;
}
