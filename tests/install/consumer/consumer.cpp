// Embedding hmco: a one-cell seesaw study built in code, run on the engine, written as a result
// file through hmco::results. Usage: hmco_consumer OUT.h5 (prints the runs and env-steps done).
#include <cstdio>
#include <mutex>
#include <vector>

#include "analysis/results/result_writer.hpp"
#include "engine/runner.hpp"
#include "engine/study_builders.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.h5\n", argv[0]);
    return 2;
  }
  hmco::CellOptions cell;
  cell.scenario = hmco::ScenarioKind::kSeesaw;
  cell.learning.horizon = 120;
  cell.learning.gamma = 0.95;
  cell.learning.max_updates = 5;
  cell.agents.push_back(hmco::seesaw_agent("machine", {1}, 1.0, 0.0, 1.0));
  std::string why;
  if (!hmco::is_valid(cell, &why)) {
    std::fprintf(stderr, "invalid cell: %s\n", why.c_str());
    return 1;
  }
  const hmco::Study study = hmco::single_cell_study(cell, /*replicates=*/4, /*seed=*/7, "consumer");

  hmco::results::RunMetadata meta;
  meta.version = HMCO_CONSUMER_VERSION;
  meta.command_line = "hmco_consumer";
  hmco::results::ResultWriter writer(argv[1], study, meta);
  std::vector<std::int64_t> runs;
  for (std::int64_t r = 0; r < study.num_runs(); ++r) runs.push_back(r);
  // The sink is called from the engine's worker threads, concurrently; the writer is single-threaded
  // (libhdf5 is not thread-safe). So the sink only collects, under a lock, and this thread writes.
  // (hmco run hands records to its writer thread through a queue instead: studies/cli/record_queue.hpp.)
  std::mutex finished_lock;
  std::vector<hmco::RunRecord> finished;
  hmco::EngineSummary summary;
  hmco::run_study(study, runs, {/*threads=*/2, /*lanes=*/0},
                  [&](hmco::RunRecord&& rec) {
                    const std::lock_guard<std::mutex> hold(finished_lock);
                    finished.push_back(std::move(rec));
                  },
                  nullptr, &summary);
  for (hmco::RunRecord& rec : finished) writer.write(std::move(rec));
  meta.wall_seconds = summary.wall_seconds;
  meta.env_steps = summary.env_steps;
  meta.threads = summary.threads_used;
  meta.lanes = summary.lanes_used;
  writer.finish(meta);
  std::printf("runs %lld env_steps %lld\n", static_cast<long long>(summary.runs_done),
              static_cast<long long>(summary.env_steps));
  return 0;
}
