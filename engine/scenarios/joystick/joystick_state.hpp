#pragma once
// The joystick's per-lane state, declared once (engine/scenarios/lane_state.hpp): JoystickScenario
// allocates it, wires its kernels to it, and its registration's memory() counts it. Every array is
// (lanes) long unless said; the rbf arrays exist only for the rbf family's path that uses them.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "engine/options.hpp"
#include "engine/policy/rbf_field.hpp"
#include "engine/scenarios/lane_state.hpp"

namespace hmco {

// The sizes the study's first cell gives the state (rbf_grid and rbf_support are the same in every
// cell: not sweepable).
struct JoystickShape {
  explicit JoystickShape(const CellOptions& first) {
    const AgentOptions& agent = first.agents.at(0);
    grid = static_cast<int>(std::lround(std::sqrt(static_cast<double>(agent.init.size()))));
    window = grid;
    if (agent.policy == PolicyFamily::kRbf) {
      window = rbf_window(agent.rbf_grid, agent.rbf_support);
      dense_batch = window == agent.rbf_grid && agent.rbf_grid > 1;
      compact = window < agent.rbf_grid;
      recurrence = agent.rbf_grid > 1 && agent.rbf_features == RbfFeatures::kRecurrence;
    }
    const char* path = std::getenv("HMCO_RBF_PATH");
    reference = path != nullptr && std::strcmp(path, "reference") == 0;
  }
  int grid = 1;                 // n per axis, H = n² (rotation: 1)
  int window = 1;               // m, centres per axis a step touches (rbf_window; rotation: 1)
  bool dense_batch = false;     // dense rbf features (window = grid > 1): the score is buffered in batches
  bool compact = false;         // compact rbf features (window < grid): packed windows of W and z
  bool recurrence = false;      // agents.<name>.rbf_features = "recurrence" (grid > 1): its scratch rows
  bool reference = false;       // HMCO_RBF_PATH=reference: the scalar per-lane path (joystick.hpp)
  std::int64_t params() const { return static_cast<std::int64_t>(grid) * grid; }
};

class JoystickState {
 public:
  explicit JoystickState(const CellOptions& first) : shape(first) {}
  const JoystickShape shape;
  LaneState table;

  // Environment state is public, as in MuJoCo's mjData: tests and tools read and set it.
  // Environment (written by step and episode starts).
  LaneArray<double> cursor_x{table, "cursor_x"}, cursor_y{table, "cursor_y"};  // cursor p [units]
  LaneArray<double> target_x{table, "target_x"}, target_y{table, "target_y"};  // target q [units]

  // Cell constants copied at run start (read by step).
  LaneArray<double> screen{table, "screen"};            // L [units]
  LaneArray<double> dt{table, "dt"};                    // Δt [s]
  LaneArray<double> reach2{table, "reach2"};            // reach_radius² [units²]
  LaneArray<double> human_noise{table, "human_noise"};  // η_max [rad]
  // 1 = ψ constant between updates (uniform twist, no human noise, rotation); lanes without a run
  // count as fast: nothing to prepare.
  LaneArray<std::uint8_t> fast{table, "fast", 1, 1};

  // cos ψ, sin ψ of the step: cached by policy_changed for fast lanes, recomputed each step for the others.
  LaneArray<double> cos_psi{table, "cos_psi"}, sin_psi{table, "sin_psi"};

  // φ(p) at the pre-step cursor, rbf family, reference path only (lanes × H).
  LaneArray<double> features{table, "features", shape.reference ? shape.params() : 0};
  // rbf family, vector path (engine/policy/rbf_field.hpp): the pre-step cursor's separable features.
  LaneArray<double> rbf_gx{table, "rbf_gx", shape.grid}, rbf_gy{table, "rbf_gy", shape.grid};  // (n × lanes, row stride lanes, window rows used)
  LaneArray<double> rbf_first_x{table, "rbf_first_x"}, rbf_first_y{table, "rbf_first_y"};  // first centre index of the window
  LaneArray<double> step_score{table, "step_score"};            // ∂ log π/∂θ(p) of the step
  LaneArray<double> step_remaining2{table, "step_remaining2"};  // ‖q − p'‖² after the step [units²]

  // The adapting human (engine/MODEL.md §6.4; engine/scenarios/joystick/joystick_human.hpp).
  LaneArray<std::uint8_t> human_adapts{table, "human_adapts"};  // 1 = the lane's human adapts after every episode
  LaneArray<double> human_fast{table, "human_fast"}, human_slow{table, "human_slow"};  // x_f, x_s [rad]; x = x_f + x_s, 0 for a fixed human
  LaneArray<double> episode_error{table, "episode_error"};  // Σ signed angle(d, Δp) over the episode's moving steps [rad]
  LaneArray<double> episode_moves{table, "episode_moves"};  // the number of those steps

 protected:
  // β₀ (shifted by the task change in force), β₁ − β₀, field (0 uniform, 1 linear_x, 2 vortex)
  LaneArray<double> twist0_{table, "twist0"}, twist_delta_{table, "twist_delta"}, twist_kind_{table, "twist_kind"};
  // β₀ − x, the twist as the adapting human's aim leaves it (= twist0_ bit for bit when x = 0): the
  // β₀ that ψ is formed from, so a fast lane's cached ψ and the rbf kernel see the human.
  LaneArray<double> aim0_{table, "aim0"};
  LaneArray<double> prev_x_{table, "prev_x"}, prev_y_{table, "prev_y"};  // the pre-step cursor, kept only while some lane's human adapts
  // Dense rbf: each lane's buffered steps (JoystickRbfArrays::step_features). The agent's z then
  // lags by up to kRbfScoreBatch − 1 steps: end_episode adds them before the runner reads z, so z
  // is complete at every episode end (not between steps).
  LaneArray<double> rbf_step_features_{table, "rbf_step_features", shape.dense_batch ? kRbfScoreBatch * 2 * shape.grid : 0};
  LaneArray<double> rbf_step_scores_{table, "rbf_step_scores", shape.dense_batch ? kRbfScoreBatch : 0};
  LaneArray<int> rbf_buffered_{table, "rbf_buffered", shape.dense_batch ? 1 : 0};
  // Compact rbf: each lane's packed windows of W and z (JoystickRbfArrays::window_w: whole chunks of
  // 8 lanes, rbf_packed_size), the first centre indices of the packed window (−1 = none) and the
  // entries of z the episode's windows touched (ScoreRows' lo and hi, lanes × n each).
  LaneArray<double> rbf_window_w_{table, "rbf_window_w", compact_window2(), 0.0, 8};
  LaneArray<double> rbf_window_z_{table, "rbf_window_z", compact_window2(), 0.0, 8};
  LaneArray<double> rbf_window_x_{table, "rbf_window_x", shape.compact ? 1 : 0, -1.0};
  LaneArray<double> rbf_window_y_{table, "rbf_window_y", shape.compact ? 1 : 0, -1.0};
  LaneArray<double> rbf_window_scratch_{table, "rbf_window_scratch", shape.compact ? 1 : 0};
  LaneArray<int> rbf_touched_lo_{table, "rbf_touched_lo", shape.compact ? shape.grid : 0};
  LaneArray<int> rbf_touched_hi_{table, "rbf_touched_hi", shape.compact ? shape.grid : 0};
  // The rbf kernels' scratch (JoystickRbfArrays); the recurrence's rows only where the study asks for it.
  LaneArray<double> rbf_recurrence_{table, "rbf_recurrence", shape.recurrence ? 2 * kRbfRecurrenceRows : 0};
  LaneArray<double> scratch_spacing_{table, "scratch_spacing"}, scratch_inv2w2_{table, "scratch_inv2w2"},
      scratch_radius2_{table, "scratch_radius2"}, scratch_sum_x_{table, "scratch_sum_x"},
      scratch_sum_y_{table, "scratch_sum_y"}, scratch_psi_{table, "scratch_psi"};

 private:
  std::int64_t compact_window2() const { return shape.compact ? static_cast<std::int64_t>(shape.window) * shape.window : 0; }
};

}  // namespace hmco
