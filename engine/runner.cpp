#include "engine/runner.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <string>

#include "engine/block_runner.hpp"
#include "engine/scenarios/registry.hpp"

namespace hmco {

int default_lanes_per_thread(const Study& study) {
  int lanes = kDefaultLanesPerThread;
  for (const CellOptions& cell : study.cells)
    if (const ScenarioRegistration* r = find_scenario(cell.scenario); r != nullptr && r->preferred_lanes != nullptr)
      lanes = std::min(lanes, r->preferred_lanes(cell));
  return std::max(lanes, 1);
}

void run_study(const Study& study, const std::vector<std::int64_t>& runs, const EngineOptions& options,
               const RecordSink& sink, const std::atomic<bool>* stop, EngineSummary* summary) {
  // The config layer's rules, for studies built in code too (tests, benches, study_builders.hpp).
  for (std::size_t c = 0; c < study.cells.size(); ++c) {
    std::string why;
    if (!is_valid(study.cells[c], &why))
      throw std::invalid_argument("run_study: cell " + std::to_string(c) + ": " + why);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  const std::int64_t wanted =
      options.lanes > 0 ? options.lanes : static_cast<std::int64_t>(default_lanes_per_thread(study)) * threads;
  // Never more lanes than runs, and one block per thread: each block pulls from the shared queue.
  const int lanes = static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(wanted, runs.size())));
  const int blocks = std::min(threads, lanes);
  RunQueue queue(&runs);
  std::atomic<std::int64_t> steps{0}, done{0};
  const RecordSink counting_sink = [&](RunRecord&& rec) {
    done.fetch_add(1, std::memory_order_relaxed);
    sink(std::move(rec));
  };
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(0, blocks, 1, [&](int b) {
      // Lanes split as evenly as possible; block b gets lanes/blocks (+1 for the first lanes%blocks).
      const int block_lanes = lanes / blocks + (b < lanes % blocks ? 1 : 0);
      BlockRunner block(study, block_lanes);
      steps.fetch_add(block.run(&queue, counting_sink, stop), std::memory_order_relaxed);
    });
  });
  summary->threads_used = threads;
  summary->lanes_used = lanes;
  summary->runs_done = done.load();
  summary->env_steps = steps.load();
  summary->interrupted = stop && stop->load() && summary->runs_done < static_cast<std::int64_t>(runs.size());
  summary->wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

RunRecord run_single(const Study& study, std::int64_t run) {
  const std::vector<std::int64_t> runs{run};
  RunQueue queue(&runs);
  RunRecord out;
  BlockRunner block(study, 1);
  block.run(&queue, [&](RunRecord&& rec) { out = std::move(rec); }, nullptr);
  return out;
}

}  // namespace hmco
