#include "engine/scenarios/joystick/joystick.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>

#include "engine/fast_math.hpp"
#include "engine/isa.hpp"
#include "engine/policy/angle_policy.hpp"
#include "engine/policy/rbf_field.hpp"
#include "engine/rng.hpp"
#include "engine/scenarios/joystick/joystick_human.hpp"
#include "engine/scenarios/joystick/joystick_kernel.hpp"
#include "engine/scenarios/joystick/twist_schedule.hpp"

namespace hmco {

JoystickScenario::JoystickScenario(Lanes* lanes) : JoystickState(*lanes->cell.at(0)), lanes_(*lanes) {
  const int n = lanes_.count;
  table.allocate(n);
  const AgentLanes& agent = lanes_.agents.at(0);
  rbf_reference_ = shape.reference;
  const int grid = shape.grid;
  rbf_.grid = grid;
  rbf_.window = grid;
  rbf_.stride = n;
  rbf_.seed = lanes_.seed;
  rbf_.stream = lanes_.stream_id.data();
  rbf_.position = lanes_.run_steps.data();
  rbf_.twist = aim0_.data();  // β₀ − x: the human's aim rotates the whole field
  rbf_.twist_delta = twist_delta_.data();
  rbf_.twist_kind = twist_kind_.data();
  rbf_.screen = screen.data();
  rbf_.cursor_x = cursor_x.data();
  rbf_.cursor_y = cursor_y.data();
  rbf_.weights = agent.theta.data();
  rbf_.spacing = scratch_spacing_.data();
  rbf_.inv_two_width2 = scratch_inv2w2_.data();
  rbf_.radius2 = scratch_radius2_.data();
  rbf_.sum_x = scratch_sum_x_.data();
  rbf_.sum_y = scratch_sum_y_.data();
  rbf_.psi = scratch_psi_.data();
  rbf_.first_x = rbf_first_x.data();
  rbf_.first_y = rbf_first_y.data();
  rbf_.gx = rbf_gx.data();
  rbf_.gy = rbf_gy.data();
  rbf_.cos_psi = cos_psi.data();
  rbf_.sin_psi = sin_psi.data();
  rbf_.step_score = step_score.data();
  rbf_.score = lanes_.agents[0].score.data();
  rbf_.step_features = rbf_step_features_.data();  // dense rbf only (else null)
  rbf_.step_scores = rbf_step_scores_.data();
  rbf_.buffered = rbf_buffered_.data();
  rbf_.recurrence = rbf_recurrence_.data();  // null unless agents.<name>.rbf_features = "recurrence"
  if (shape.compact) {  // pack each lane's window
    rbf_touched_ = ScoreRows(n, grid, grid, rbf_touched_lo_.data(), rbf_touched_hi_.data());
    rbf_.window_w = rbf_window_w_.data();
    rbf_.window_z = rbf_window_z_.data();
    rbf_.window_x = rbf_window_x_.data();
    rbf_.window_y = rbf_window_y_.data();
    rbf_.window_scratch = rbf_window_scratch_.data();
    rbf_.touched = &rbf_touched_;
  }
  // The kernel's arrays never move after this point.
  kernel_.seed = lanes_.seed;
  kernel_.stream = lanes_.stream_id.data();
  kernel_.position = lanes_.run_steps.data();
  kernel_.cos_psi = cos_psi.data();
  kernel_.sin_psi = sin_psi.data();
  kernel_.sigma_sqrt = agent.sigma_sqrt.data();
  kernel_.dt = dt.data();
  kernel_.screen = screen.data();
  kernel_.target_x = target_x.data();
  kernel_.target_y = target_y.data();
  kernel_.cursor_x = cursor_x.data();
  kernel_.cursor_y = cursor_y.data();
  kernel_.reward = lanes_.reward.data();
  kernel_.remaining2 = step_remaining2.data();
  kernel_.score = step_score.data();
}

double JoystickScenario::twist_at(int lane, double x, double y) const {
  const JoystickOptions& o = joystick_options(*lanes_.cell[lane]);
  const double beta0 = twist0_[lane], delta = twist_delta_[lane];  // = twist_rad, twist_end_rad − twist_rad unshifted
  switch (o.twist_field) {
    case TwistField::kUniform: return beta0;
    case TwistField::kLinearX: return beta0 + delta * x / o.screen;
    case TwistField::kVortex: {
      // β grows with the distance from the centre, from twist_deg there to twist_deg_end at a corner.
      const double half = 0.5 * o.screen;
      const double r = std::sqrt((x - half) * (x - half) + (y - half) * (y - half)) / (half * std::numbers::sqrt2);
      return beta0 + delta * r;
    }
  }
  return beta0;
}

void JoystickScenario::apply_twist_change(int lane) {
  const JoystickOptions& o = joystick_options(*lanes_.cell[lane]);
  if (o.twist_change_rad == 0.0) return;  // twist0_ stays twist_rad: a stationary task keeps its bits
  const double share = twist_change_fraction(lanes_.agents[0].updates[lane], o.twist_change_update, o.twist_change_span);
  twist0_[lane] = o.twist_rad + o.twist_change_rad * share;  // the whole field shifts (linear_x, vortex too)
}

int JoystickScenario::task_settled_update(int lane) const {
  const JoystickOptions& o = joystick_options(*lanes_.cell[lane]);
  if (o.twist_change_rad == 0.0) return 0;
  return static_cast<int>(twist_settled_update(o.twist_change_update, o.twist_change_span));
}

void JoystickScenario::draw_cursor_and_target(int lane, DrawPurpose purpose, bool cursor) {
  const Philox4x32Block w = draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], purpose);
  const double l = screen[lane];
  target_x[lane] = l * uniform_open(w[0]);
  target_y[lane] = l * uniform_open(w[1]);
  if (cursor) {
    cursor_x[lane] = l * uniform_open(w[2]);
    cursor_y[lane] = l * uniform_open(w[3]);
  }
}

void JoystickScenario::start_run(int lane) {
  const CellOptions& cell = *lanes_.cell[lane];
  const JoystickOptions& o = joystick_options(cell);
  const AgentOptions& agent = cell.agents.at(0);
  rbf_grid_ = agent.policy == PolicyFamily::kRbf ? agent.rbf_grid : 0;
  rbf_support_ = agent.policy == PolicyFamily::kRbf ? agent.rbf_support : 0.0;
  if (rbf_grid_ > 0) {
    rbf_.support = rbf_support_;
    rbf_.window = rbf_window(rbf_grid_, rbf_support_);
  }
  if (rbf_buffered_.size() > 0) rbf_buffered_[lane] = 0;
  if (rbf_touched_.size() > 0) {  // z and θ were reset: the last run's window means nothing now
    rbf_touched_.clear(lane);
    rbf_window_x_[lane] = rbf_window_y_[lane] = -1.0;
  }
  twist0_[lane] = o.twist_rad;
  twist_delta_[lane] = o.twist_end_rad - o.twist_rad;
  const bool was_field = twist_kind_[lane] != 0.0;
  twist_kind_[lane] = o.twist_field == TwistField::kLinearX ? 1.0 : (o.twist_field == TwistField::kVortex ? 2.0 : 0.0);
  field_lanes_ += static_cast<int>(twist_kind_[lane] != 0.0) - static_cast<int>(was_field);
  const bool was_noisy = human_noise[lane] != 0.0;
  screen[lane] = o.screen;
  dt[lane] = cell.learning.dt;
  reach2[lane] = o.reach_radius * o.reach_radius;
  human_noise[lane] = o.human_noise_rad;
  noisy_lanes_ += static_cast<int>(o.human_noise_rad != 0.0) - static_cast<int>(was_noisy);
  const bool was_fast = fast[lane];
  // rbf_grid = 1 is the rotation family (one normalised feature is 1): it takes the rotation path.
  fast[lane] = o.twist_field == TwistField::kUniform && o.human_noise_rad == 0.0 && rbf_grid_ <= 1;
  slow_lanes_ += static_cast<int>(was_fast) - static_cast<int>(fast[lane]);
  const JoystickHumanOptions* human = joystick_human(cell);
  adapting_lanes_ += static_cast<int>(human != nullptr) - static_cast<int>(human_adapts[lane]);
  human_adapts[lane] = human != nullptr;
  human_fast[lane] = 0.0;
  human_slow[lane] = human ? human->x0_rad : 0.0;
  episode_error[lane] = 0.0;
  episode_moves[lane] = 0.0;
  cursor_x[lane] = o.start_x;
  cursor_y[lane] = o.start_y;
  draw_cursor_and_target(lane, DrawPurpose::kRunStart, o.start == StartMode::kRandom);
  policy_changed(lane);
}

const ScoreRows* JoystickScenario::score_rows(int agent) const {
  return agent == 0 && rbf_touched_.size() > 0 ? &rbf_touched_ : nullptr;
}

void JoystickScenario::end_episode(int lane) {
  if (rbf_.buffered != nullptr || rbf_.window_z != nullptr)
    joystick_rbf_flush_kernel(active_isa(), rbf_, lane, lane + 1);  // z is read next
  if (!human_adapts[lane]) return;
  const JoystickHumanOptions& h = *joystick_human(*lanes_.cell[lane]);
  // e_n (engine/MODEL.md §6.4); an episode without movement teaches nothing.
  const double error = episode_moves[lane] > 0 ? episode_error[lane] / episode_moves[lane] : 0.0;
  const TwoState x = adapt_two_state(h, {human_fast[lane], human_slow[lane]}, error);
  human_fast[lane] = x.fast;
  human_slow[lane] = x.slow;
  episode_error[lane] = 0.0;
  episode_moves[lane] = 0.0;
  refresh_aim(lane);  // x changed: a fast lane's ψ is constant only between the human's updates
}

double JoystickScenario::output_state(int /*output*/, int lane) const { return human_fast[lane] + human_slow[lane]; }

void JoystickScenario::start_episode(int lane) {
  if (rbf_.buffered != nullptr) rbf_buffered_[lane] = 0;  // z was cleared: nothing of the last episode is pending
  if (rbf_touched_.size() > 0) clear_packed_score(lane);
  const JoystickOptions& o = joystick_options(*lanes_.cell[lane]);
  switch (o.start) {
    case StartMode::kFixed:
      cursor_x[lane] = o.start_x;
      cursor_y[lane] = o.start_y;
      draw_cursor_and_target(lane, DrawPurpose::kEpisodeStart, false);
      break;
    case StartMode::kRandom:  // exploring starts, thesis §5.1.3
      draw_cursor_and_target(lane, DrawPurpose::kEpisodeStart, true);
      break;
    case StartMode::kContinue:  // the session goes on; a reached target was replaced
      if (lanes_.done[lane]) draw_cursor_and_target(lane, DrawPurpose::kTarget, false);
      break;
  }
}

void JoystickScenario::clear_packed_score(int lane) {
  rbf_touched_.clear(lane);
  if (rbf_window_x_[lane] < 0.0) return;
  // The runner cleared z: the packed window's z entries are +0 as well, and still touched.
  const int m2 = rbf_.window * rbf_.window;
  for (int e = 0; e < m2; ++e) rbf_window_z_[rbf_packed_index(lane, m2, e)] = 0.0;
  rbf_touched_.add_window(lane, static_cast<int>(rbf_window_x_[lane]), static_cast<int>(rbf_window_y_[lane]),
                          rbf_.window);
}

void JoystickScenario::policy_changed(int lane) {
  if (rbf_.window_z != nullptr) {  // a packed window holds W's old entries: write z's back, pack anew next step
    joystick_rbf_flush_kernel(active_isa(), rbf_, lane, lane + 1);
    rbf_window_x_[lane] = rbf_window_y_[lane] = -1.0;
  }
  apply_twist_change(lane);  // an update may also move the task (engine/MODEL.md §6.5)
  refresh_aim(lane);
}

void JoystickScenario::refresh_aim(int lane) {
  aim0_[lane] = twist0_[lane] - (human_fast[lane] + human_slow[lane]);  // x = 0: β₀ exactly
  if (!fast[lane]) return;
  const double psi = aim0_[lane] - lanes_.agents[0].theta(lane, 0);
  sincos_radians(psi, &sin_psi[lane], &cos_psi[lane]);
}

void JoystickScenario::keep_pre_step_cursor(int begin, int end) {
  if (adapting_lanes_ == 0) return;  // the fixed human's path: no copy
  std::copy(cursor_x.data() + begin, cursor_x.data() + end, prev_x_.data() + begin);
  std::copy(cursor_y.data() + begin, cursor_y.data() + end, prev_y_.data() + begin);
}

void JoystickScenario::accumulate_error(int begin, int end) {
  for (int lane = begin; lane < end; ++lane) {
    if (!human_adapts[lane]) continue;
    const double px = prev_x_[lane], py = prev_y_[lane];
    const double mx = cursor_x[lane] - px, my = cursor_y[lane] - py;
    const double dx = target_x[lane] - px, dy = target_y[lane] - py;
    // A pinned cursor, or one on the target (d undefined), has no direction error.
    if (std::sqrt(mx * mx + my * my) <= 1e-12 || (dx == 0.0 && dy == 0.0)) continue;
    episode_error[lane] += signed_angle(dx, dy, mx, my);
    episode_moves[lane] += 1.0;
  }
}

void JoystickScenario::prepare_slow_lanes(int begin, int end) {
  const AgentLanes& agent = lanes_.agents[0];
  const int params = agent.params;
  for (int lane = begin; lane < end; ++lane) {
    if (fast[lane]) continue;
    const double px = cursor_x[lane], py = cursor_y[lane];
    // η comes from word 2 of the step's block, as in the main pass (which re-derives the block).
    const Philox4x32Block w = draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], DrawPurpose::kStep0);
    const double eta = human_noise[lane] * (2.0 * uniform_open(w[2]) - 1.0);
    double theta_p = agent.theta(lane, 0);
    if (rbf_grid_ > 1) {
      double* phi = features.row(lane);
      rbf_features(rbf_grid_, screen[lane], px, py, phi);
      const double* weights = agent.theta.row(lane).data();
      theta_p = 0.0;
      for (int h = 0; h < params; ++h) theta_p += weights[h] * phi[h];
    }
    // Eqs. 5.1–5.3, the human's aim −x included (§6.4; x = 0 leaves the bits of before)
    const double aim = human_fast[lane] + human_slow[lane];
    sincos_radians((twist_at(lane, px, py) - aim) + eta - theta_p, &sin_psi[lane], &cos_psi[lane]);
  }
}

void JoystickScenario::step_rbf(int begin, int end) {
  rbf_.human_noise = noisy_lanes_ > 0 ? human_noise.data() : nullptr;
  rbf_.twist_kind = field_lanes_ > 0 ? twist_kind_.data() : nullptr;
  const Isa isa = active_isa();
  joystick_rbf_prepare_kernel(isa, rbf_, begin, end);
  keep_pre_step_cursor(begin, end);
  joystick_step_kernel(isa, kernel_, begin, end);
  if (adapting_lanes_ > 0) accumulate_error(begin, end);
  joystick_finish_kernel(isa, step_remaining2.data(), reach2.data(), lanes_.done.data(), nullptr, nullptr, begin, end);
  joystick_rbf_score_kernel(isa, rbf_, begin, end);  // z += φ(p)·∂ log π/∂θ(p), φ at the pre-step cursor
}

void JoystickScenario::step(int begin, int end) {
  if (rbf_grid_ > 1 && !(rbf_reference_ && rbf_support_ == 0.0)) return step_rbf(begin, end);
  if (slow_lanes_ > 0) prepare_slow_lanes(begin, end);
  AgentLanes& agent = lanes_.agents[0];
  keep_pre_step_cursor(begin, end);
  const Isa isa = active_isa();
  joystick_step_kernel(isa, kernel_, begin, end);
  if (adapting_lanes_ > 0) accumulate_error(begin, end);
  // Kept out of the step kernel's loop: a byte-sized store there stops it from vectorising.
  // Rotation (and rbf_grid = 1, φ = 1): z is (lanes × 1) and gets the step's score here too.
  joystick_finish_kernel(isa, step_remaining2.data(), reach2.data(), lanes_.done.data(), step_score.data(),
                         rbf_grid_ <= 1 ? agent.score.data() : nullptr, begin, end);
  if (rbf_grid_ <= 1) return;
  const int params = agent.params;
  for (int lane = begin; lane < end; ++lane) {  // z += φ(p)·∂ log π/∂θ(p), φ at the pre-step cursor
    double* z = agent.score.row(lane).data();
    const double* phi = features.row(lane);
    for (int h = 0; h < params; ++h) z[h] += phi[h] * step_score[lane];
  }
}

}  // namespace hmco
