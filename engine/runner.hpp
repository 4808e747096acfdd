#pragma once
// The one entry point of the engine: advance a study's runs in lockstep lanes under TBB and hand
// every finished run to a sink. A run's result depends only on (study, seed, run index): it is
// bit-identical for any thread count, lane count or order of completion.
#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/study.hpp"

namespace hmco {

struct EngineOptions {
  int threads = 0;                  // worker threads; 0 = all hardware threads
  int lanes = 0;                    // runs in flight in total; 0 = default_lanes_per_thread per thread
};

// Lanes per thread when none are asked for: kDefaultLanesPerThread (engine/scenarios/registry.hpp; benches: within a few % of the
// best count for the built-in scenarios), or fewer where a cell's scenario prefers fewer
// (ScenarioRegistration::preferred_lanes: e.g. a policy whose per-lane state would outgrow the
// core's share of L2). At least 1.
int default_lanes_per_thread(const Study& study);

struct EngineSummary {
  int threads_used = 0;
  int lanes_used = 0;
  std::int64_t runs_done = 0;
  std::int64_t env_steps = 0;
  double wall_seconds = 0.0;
  bool interrupted = false;         // `stop` was raised before every run was dispatched
};

// Called from worker threads, possibly concurrently: must be thread-safe.
using RecordSink = std::function<void(RunRecord&&)>;

// Simulates the listed runs (global run indices of `study`). When `stop` becomes true, no new run
// starts; runs in flight are dropped (never half-written). Outputs by pointer, inputs by reference.
void run_study(const Study& study, const std::vector<std::int64_t>& runs, const EngineOptions& options,
               const RecordSink& sink, const std::atomic<bool>* stop, EngineSummary* summary);

// One run alone in one lane: the serial reference that batched results must equal bit for bit.
RunRecord run_single(const Study& study, std::int64_t run);

}  // namespace hmco
