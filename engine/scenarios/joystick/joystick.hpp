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
#include "engine/scenarios/scenario.hpp"

namespace hmco {

class JoystickScenario final : public Scenario {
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

  // Environment state is public, as in MuJoCo's mjData: tests and tools read and set it.

  // Environment (written by step and episode starts).
  Eigen::ArrayXd cursor_x, cursor_y;  // cursor p [units] (lanes)
  Eigen::ArrayXd target_x, target_y;  // target q [units] (lanes)

  // Cell constants copied at run start (read by step).
  Eigen::ArrayXd screen;            // L [units] (lanes)
  Eigen::ArrayXd dt;                // Δt [s] (lanes)
  Eigen::ArrayXd reach2;            // reach_radius² [units²] (lanes)
  Eigen::ArrayXd human_noise;       // η_max [rad] (lanes)
  ArrayXu8 fast;                    // 1 = ψ constant between updates (uniform twist, no human noise, rotation) (lanes)

  // cos ψ, sin ψ of the step: cached by policy_changed for fast lanes, recomputed each step for the others.
  Eigen::ArrayXd cos_psi, sin_psi;  // (lanes)

  RowArray features;                // φ(p) at the pre-step cursor, rbf family, reference path only (lanes × H)
  // rbf family, vector path (engine/policy/rbf_field.hpp): the pre-step cursor's separable features.
  Eigen::ArrayXd rbf_gx, rbf_gy;    // normalised features of the window per axis (n × lanes, row-major, window rows used)
  Eigen::ArrayXd rbf_first_x, rbf_first_y;  // first centre index of the window (lanes)
  Eigen::ArrayXd step_score;        // ∂ log π/∂θ(p) of the step (lanes)
  Eigen::ArrayXd step_remaining2;   // ‖q − p'‖² after the step [units²] (lanes)

  // The adapting human (engine/MODEL.md §6.4; engine/scenarios/joystick/joystick_human.hpp).
  ArrayXu8 human_adapts;            // 1 = the lane's human adapts after every episode (lanes)
  Eigen::ArrayXd human_fast, human_slow;  // x_f, x_s [rad]; x = x_f + x_s, 0 for a fixed human (lanes)
  Eigen::ArrayXd episode_error;     // Σ signed angle(d, Δp) over the episode's moving steps [rad] (lanes)
  Eigen::ArrayXd episode_moves;     // the number of those steps (lanes)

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
  // β₀ (shifted by the task change in force), β₁ − β₀, field (0 uniform, 1 linear_x, 2 vortex) (lanes)
  Eigen::ArrayXd twist0_, twist_delta_, twist_kind_;
  // β₀ − x, the twist as the adapting human's aim leaves it (= twist0_ bit for bit when x = 0): the
  // β₀ that ψ is formed from, so a fast lane's cached ψ and the rbf kernel see the human (lanes).
  Eigen::ArrayXd aim0_;
  Eigen::ArrayXd prev_x_, prev_y_;  // the pre-step cursor, kept only while some lane's human adapts (lanes)
  int adapting_lanes_ = 0;          // lanes whose human adapts
  // Dense rbf: each lane's buffered steps (JoystickRbfArrays::step_features); sized at the first run.
  // The agent's z then lags by up to kRbfScoreBatch − 1 steps: end_episode adds them before the
  // runner reads z, so z is complete at every episode end (not between steps).
  Eigen::ArrayXd rbf_step_features_, rbf_step_scores_;
  Eigen::ArrayXi rbf_buffered_;
  // Compact rbf: each lane's packed windows of W and z (JoystickRbfArrays::window_w) and the entries of z
  // the episode's windows touched; sized at the first run.
  Eigen::ArrayXd rbf_window_w_, rbf_window_z_, rbf_window_x_, rbf_window_y_, rbf_window_scratch_;
  ScoreRows rbf_touched_;
  Eigen::ArrayXd scratch_spacing_, scratch_inv2w2_, scratch_radius2_, scratch_sum_x_, scratch_sum_y_, scratch_psi_;
};

}  // namespace hmco
