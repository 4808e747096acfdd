// Embedding hmco: a one-cell seesaw study built in code, run on the engine, written as a result
// file through hmco::results. Usage: hmco_consumer OUT.h5 (prints the runs and env-steps done).
#include <cstdio>
#include <mutex>
#include <vector>

#include "analysis/results/result_writer.hpp"
#include "engine/runner.hpp"
#include "engine/scenarios/seesaw/seesaw_builders.hpp"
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
  hmco::Study study = hmco::single_cell_study(cell, /*replicates=*/4, /*seed=*/7, "consumer");
  // A result file is read only as the study its stored config describes (analysis/results/FORMAT.md):
  // an embedder stores the resolved config of what it ran, every key stated, as `hmco run` writes it
  // (this is the resolved config of the study file with the settings above).
  study.resolved_toml = R"([study]
name = "consumer"
replicates = 4
seed = 7
streams = "independent"

[scenario]
kind = "seesaw"
horizon = 120
dt = 0.016666666666666666
inertia = 1.0
human_kp = 10.0
human_kd = 0.0
human_noise = 0.0
start = "random"
angle0_max = 0.5
angle0 = 0.5
fall_angle = 0.0

[learning]
gamma = 0.95
return = "discounted"
alpha0 = 0.9
alpha_schedule = "harmonic"
alpha_power = 0.6
update = "lm"
lm_lambda0 = 0.1
lm_lambda_decay = 0.9
n_min = 10
n_max = 100
grad_rel_tol = 0.1
grad_abs_tol = 0.0
update_on_nmax = true
max_updates = 5
max_episodes = 1000000
theta_tol = 0.001
patience = 3
theta_abs_max = 1e+06
sync = false

[human]
adapt = "none"
retention = 0.95
rate = 5.0
kp_min = 0.0
kp_max = 1000.0

[record]
episodes = false

[[agents]]
name = "machine"
learns = ["kd"]
exploration = "action"
sigma = 1.0
sigma_min = 0.001
sigma_decay = 1.0
init = { kp = 0.0, kd = 1.0 }
)";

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
