// A plain driver for peak-RSS measurement (`/usr/bin/time -v` in run_all) and quick sizing probes:
// runs a study built in code and discards every record, then prints the engine summary as JSON.
//   bench_memory_driver [scenario=joystick|seesaw] [runs=1000000] [max_updates=5] [threads=0]
//                       [lanes=0] [horizon=0 (scenario default)] [n_episodes=0 (SE rule 10..100)]
// The memory case is the default: a joystick study of 10⁶ runs with max_updates = 5.
// run_all passes horizon 10 and n_episodes 2 so that the 10⁶ runs finish in seconds; memory is
// about how many runs a study holds, not how long each one is.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "benches/bench_common.hpp"

int main(int argc, char** argv) {
  using namespace hmco;
  using namespace hmco::bench;
  const std::string scenario = argc > 1 ? argv[1] : "joystick";
  const long long runs = argc > 2 ? std::atoll(argv[2]) : 1000000;
  const int max_updates = argc > 3 ? std::atoi(argv[3]) : 5;
  const int threads = argc > 4 ? std::atoi(argv[4]) : 0;
  const int lanes = argc > 5 ? std::atoi(argv[5]) : 0;
  const int horizon = argc > 6 ? std::atoi(argv[6]) : 0;
  const int n_episodes = argc > 7 ? std::atoi(argv[7]) : 0;
  CellOptions cell = scenario == "seesaw" ? seesaw_cell(max_updates) : joystick_cell(max_updates);
  if (horizon > 0) cell.learning.horizon = horizon;
  if (n_episodes > 0) cell.learning.n_min = cell.learning.n_max = n_episodes;
  const Study study = single_cell_study(cell, static_cast<int>(runs));
  const EngineSummary s = run_discarding(study, all_runs(study), threads, lanes);
  std::printf(
      "{\"scenario\": \"%s\", \"runs\": %lld, \"max_updates\": %d, \"horizon\": %d, \"n_min\": %d, \"n_max\": %d, "
      "\"threads\": %d, \"lanes\": %d, \"runs_done\": %lld, \"env_steps\": %lld, \"wall_seconds\": %.4f, "
      "\"env_steps_per_second\": %.6g}\n",
      scenario.c_str(), runs, max_updates, cell.learning.horizon, cell.learning.n_min, cell.learning.n_max,
      s.threads_used, s.lanes_used, static_cast<long long>(s.runs_done), static_cast<long long>(s.env_steps),
      s.wall_seconds, s.env_steps / s.wall_seconds);
  return s.runs_done == runs ? 0 : 1;
}
