#pragma once
// Drives one block of lanes through Algorithm 3 (engine/MODEL.md §3–§5): every lane holds one run; all lanes
// step in lockstep; a lane whose episode ends folds it into its agents' estimators, maybe updates
// the policy, maybe finishes the run (handing its RunRecord to the sink) and then refills from the
// study's run queue, so every lane stays busy until the queue is empty.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "engine/isa.hpp"
#include "engine/lanes.hpp"
#include "engine/scenarios/run_output.hpp"
#include "engine/scenarios/scenario.hpp"

namespace hmco {

// Hands out run indices to blocks; lock-free, shared by all blocks of a study.
class RunQueue {
 public:
  explicit RunQueue(const std::vector<std::int64_t>* runs) : runs_(runs) {}
  // The next run, or false when none is left.
  bool pop(std::int64_t* run) {
    const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= runs_->size()) return false;
    *run = (*runs_)[i];
    return true;
  }

 private:
  const std::vector<std::int64_t>* runs_;
  std::atomic<std::size_t> next_{0};
};

class BlockRunner {
 public:
  BlockRunner(const Study& study, int lanes);
  // Runs until the queue is empty and every lane finished, or until `stop` (then runs in flight
  // are dropped). Returns the environment steps simulated.
  std::int64_t run(RunQueue* queue, const std::function<void(RunRecord&&)>& sink, const std::atomic<bool>* stop);

 private:
  bool assign_next_run(int lane, RunQueue* queue, const std::atomic<bool>* stop);
  void end_episode(int lane);
  void end_loop(int lane, const std::vector<int>& agents);
  void append_trace_row(int lane, const std::vector<int>& updated, const std::vector<double>& grads,
                        double return_mean, int loop_episodes, const double* step_means);
  void finish_run(int lane, Status status);
  void clear_loop(AgentLanes& agent, int lane);
  void clear_episode(int lane);
  // Where agent `agent`'s loop sums may be non-zero per lane: the union of the episode rows folded
  // since the lane's last clear_loop (engine/policy/score_rows.hpp); made on first use.
  ScoreRows& loop_rows(int agent, const ScoreRows& episode);

  const Study& study_;
  Lanes lanes_;
  std::unique_ptr<Scenario> scenario_;
  const std::function<void(RunRecord&&)>* sink_ = nullptr;
  int params_ = 0;                  // P, all agents
  int trace_rows_ = 0;              // `update` dimension
  // The scenario's declared outputs the study's file holds (study_run_outputs), and which of them
  // the run in each lane has (lanes × outputs; RunOutput::present of its cell).
  std::vector<const RunOutput*> outputs_;
  std::vector<std::uint8_t> output_on_;
  int step_slots_ = 0;              // Lanes::step_outputs
  std::vector<double> step_means_;  // (step slots) the loop means of the row being appended
  Isa isa_ = active_isa();          // instruction-set level of the bookkeeping kernel
  std::vector<int> ending_;         // lanes whose episode ends at this step (lanes)
  std::vector<std::uint8_t> ends_now_;  // 1 = the lane's episode ends at this step (lanes)
  std::vector<int> ended_scratch_;  // agents whose loop ended at this episode
  std::vector<int> updated_scratch_;  // agents that updated at this loop end
  std::vector<double> grad_scratch_;  // (P) the row's gradients, NaN for agents that did not update
  // sync: each agent's step-output sums when its loop ended (lanes × agents × step slots); the step
  // loop keeps adding to loop_output_sum while the agent waits (engine/MODEL.md §6.3).
  std::vector<double> ready_output_sum_;
  std::vector<ScoreRows> loop_rows_;  // per agent, for scenarios whose score_rows are not null
};

}  // namespace hmco
