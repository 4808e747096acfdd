#pragma once
// Indirect shared control through a twisted joystick (engine/MODEL.md §6.1, thesis §5.1): a rational
// human steers a cursor towards a target, the joystick rotates the command by β(p), and the
// machine's policy rotates it back by θ(p). One agent steers: the first (a study with more is
// accepted, but the others get no score; see joystick_registration.cpp). Its parameters are the
// correction angle (rotation) or RBF weights of a correction field (rbf).
#include <Eigen/Core>

#include "engine/lanes.hpp"
#include "engine/policy/score_rows.hpp"
#include "engine/rng.hpp"
#include "engine/scenarios/joystick/joystick_kernel.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/scenarios/joystick/joystick_state.hpp"
#include "engine/scenarios/scenario.hpp"

namespace hmco {

class JoystickScenario final : public Scenario, public JoystickState {
 public:
  explicit JoystickScenario(Lanes* lanes);
  void start_run(int lane) override;
  void start_episode(int lane) override;
  void policy_changed(int lane) override;
  void step(int begin, int end) override;
  void end_episode(int lane) override;           // the adapting human's update (engine/MODEL.md §6.4)
  static constexpr int kHumanXState = 0;  // output_state slot of its registration: the adapting human's x
  double output_state(int output, int lane) const override;  // x = x_f + x_s [rad] (where the human adapts)
  int task_settled_update(int lane) const override;
  const ScoreRows* score_rows(int agent) const override;  // compact rbf: the entries the episode's windows touched

  // The twist β(p) in force in the lane at cursor (x, y) [rad]: the cell's field, shifted by the
  // task change of the run's current update (engine/MODEL.md §6.5).
  double twist_at(int lane, double x, double y) const;

  // The per-lane state (joystick_state.hpp), public as in MuJoCo's mjData: tests and tools read and set it.
  const LaneState* lane_state() const override { return &table; }

 private:
  void draw_cursor_and_target(int lane, DrawPurpose purpose, bool cursor);
  // β₀ of the run's current update into twist0_ (a changing task only; engine/MODEL.md §6.5).
  void apply_twist_change(int lane);
  // cos ψ, sin ψ (and φ(p)) of this step for lanes whose ψ varies: twist field, human noise, rbf.
  void prepare_slow_lanes(int begin, int end);
  // aim0_ = β₀ − x and, on a fast lane, cos ψ, sin ψ: after θ, β₀ or x changed.
  void refresh_aim(int lane);
  // e_n's sums over lanes [begin, end) whose human adapts, from the pre-step cursor in prev_x_/prev_y_.
  void accumulate_error(int begin, int end);
  void keep_pre_step_cursor(int begin, int end);  // into prev_x_/prev_y_, only while some human adapts

  // Compact rbf, after the runner cleared the lane's z: nothing touched but the packed window, whose z entries are +0.
  void clear_packed_score(int lane);
  // rbf family: features, θ(p), ψ (vector path) before the step kernel; the score after it.
  void step_rbf(int begin, int end);

  Lanes& lanes_;
  JoystickKernelArrays kernel_;     // pointers into the arrays above and into Lanes
  JoystickRbfArrays rbf_;           // pointers into the rbf arrays, the scratch below and Lanes
  int rbf_grid_ = 0;                // 0 = rotation family; n for rbf (same in every cell)
  double rbf_support_ = 0.0;        // R [grid spacings], 0 = dense (same in every cell: not sweepable)
  int slow_lanes_ = 0;              // lanes with fast = 0
  int noisy_lanes_ = 0;             // lanes whose run has human noise
  int field_lanes_ = 0;             // lanes whose run's twist field is not uniform
  // HMCO_RBF_PATH=reference: the dense rbf family on the scalar per-lane path of before the vector
  // path (std::exp, n² features per step), for tests and benchmarks that compare the two.
  bool rbf_reference_ = false;
  int adapting_lanes_ = 0;          // lanes whose human adapts
  ScoreRows rbf_touched_;           // compact rbf: over rbf_touched_lo_/hi_ (joystick_state.hpp); empty otherwise
};

}  // namespace hmco
