#pragma once
// The contract every scenario fulfils. A scenario owns its SoA environment state for a block of
// lanes and, in `step`, advances every lane by one environment step: it samples the agents'
// actions from their Gaussian policies, moves the environment, writes reward / done (and its
// declared per-step outputs, Lanes::step_outputs) into Lanes, and adds ∇_θ log π(a|s) into each agent's episode score. Everything about episodes,
// loops, estimators, updates and run termination is the runner's, shared by all scenarios.
#include <limits>
#include <memory>

#include "engine/lanes.hpp"
#include "engine/policy/score_rows.hpp"

namespace hmco {

class LaneState;

class Scenario {
 public:
  virtual ~Scenario() = default;
  // A new run enters `lane` (lanes.cell / stream_id / agents' θ are set): draw its initial state.
  virtual void start_run(int lane) = 0;
  // A new episode begins in `lane` (after the first one of the run too); start mode per cell.
  virtual void start_episode(int lane) = 0;
  // θ or Σ of an agent in `lane` changed: refresh anything cached from them.
  virtual void policy_changed(int lane) = 0;
  // Advance lanes [begin, end) by one step. Must not allocate, throw or branch on other lanes.
  virtual void step(int begin, int end) = 0;
  // The episode in `lane` has just ended (called by the runner before it folds the episode): a
  // scenario whose human adapts after every episode updates the human here (engine/MODEL.md §6.4).
  virtual void end_episode(int /*lane*/) {}
  // The state its registration declares as output slot `output` (a RunOutput of source kState,
  // engine/scenarios/run_output.hpp) in `lane`; the runner samples it only for a lane whose cell
  // has that output (RunOutput::present).
  virtual double output_state(int /*output*/, int /*lane*/) const { return std::numeric_limits<double>::quiet_NaN(); }
  // The update count from which the lane's task no longer changes (engine/MODEL.md §6.5); 0 for a
  // stationary task. The runner lets no run converge before it: calm updates before a scheduled
  // change say nothing about the task that follows.
  virtual int task_settled_update(int /*lane*/) const { return 0; }
  // Where agent `agent`'s episode score z may be non-zero in each lane (engine/policy/score_rows.hpp),
  // valid whenever the runner reads or clears z; the runner folds, tests and clears only there.
  // nullptr = anywhere. Null or not is fixed from the first start_run on.
  virtual const ScoreRows* score_rows(int /*agent*/) const { return nullptr; }
  // Its per-lane state's table (engine/scenarios/lane_state.hpp), which the registration's memory()
  // counts; tests compare the two. nullptr: it keeps none.
  virtual const LaneState* lane_state() const { return nullptr; }
};

// The scenario of `kind` over `lanes` (which must outlive it).
std::unique_ptr<Scenario> make_scenario(ScenarioKind kind, Lanes* lanes);

}  // namespace hmco
