#include "engine/scenarios/joystick.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/policy/angle_policy.hpp"
#include "engine/rng.hpp"

namespace hmco {

JoystickScenario::JoystickScenario(Lanes* lanes) : lanes_(*lanes) {
  const int n = lanes_.count;
  for (Eigen::ArrayXd* a : {&cursor_x, &cursor_y, &target_x, &target_y, &screen, &dt, &reach2, &human_noise,
                            &cos_psi, &sin_psi})
    a->setZero(n);
  fast.setZero(n);
  const AgentLanes& agent = lanes_.agents.at(0);
  features.setZero(n, agent.params);
}

double JoystickScenario::twist_at(int lane, double x, double y) const {
  const JoystickOptions& o = lanes_.cell[lane]->joystick;
  switch (o.twist_field) {
    case TwistField::kUniform: return o.twist_rad;
    case TwistField::kLinearX: return o.twist_rad + (o.twist_end_rad - o.twist_rad) * x / o.screen;
    case TwistField::kVortex: {
      // β grows with the distance from the centre, from twist_deg there to twist_deg_end at a corner.
      const double half = 0.5 * o.screen;
      const double r = std::sqrt((x - half) * (x - half) + (y - half) * (y - half)) / (half * std::numbers::sqrt2);
      return o.twist_rad + (o.twist_end_rad - o.twist_rad) * r;
    }
  }
  return o.twist_rad;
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
  const JoystickOptions& o = cell.joystick;
  const AgentOptions& agent = cell.agents.at(0);
  rbf_grid_ = agent.policy == PolicyFamily::kRbf ? agent.rbf_grid : 0;
  screen[lane] = o.screen;
  dt[lane] = cell.learning.dt;
  reach2[lane] = o.reach_radius * o.reach_radius;
  human_noise[lane] = o.human_noise_rad;
  fast[lane] = o.twist_field == TwistField::kUniform && o.human_noise_rad == 0.0 && rbf_grid_ == 0;
  cursor_x[lane] = o.start_x;
  cursor_y[lane] = o.start_y;
  draw_cursor_and_target(lane, DrawPurpose::kRunStart, o.start == StartMode::kRandom);
  policy_changed(lane);
}

void JoystickScenario::start_episode(int lane) {
  const JoystickOptions& o = lanes_.cell[lane]->joystick;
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

void JoystickScenario::policy_changed(int lane) {
  if (!fast[lane]) return;
  const double psi = lanes_.cell[lane]->joystick.twist_rad - lanes_.agents[0].theta(lane, 0);
  cos_psi[lane] = std::cos(psi);
  sin_psi[lane] = std::sin(psi);
}

void JoystickScenario::step(int begin, int end) {
  AgentLanes& agent = lanes_.agents[0];
  const int params = agent.params;
  for (int lane = begin; lane < end; ++lane) {
    const double px = cursor_x[lane], py = cursor_y[lane];
    const double qx = target_x[lane], qy = target_y[lane];
    const double dist = std::sqrt((qx - px) * (qx - px) + (qy - py) * (qy - py));
    const double inv_dist = dist > 0.0 ? 1.0 / dist : 0.0;
    const Vec2 d{(qx - px) * inv_dist, (qy - py) * inv_dist};  // Eq. 5.1, unit speed

    const Philox4x32Block w = draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], DrawPurpose::kStep0);
    double noise_x, noise_y;
    box_muller(w[0], w[1], &noise_x, &noise_y);

    double c = cos_psi[lane], s = sin_psi[lane];
    double* phi = features.row(lane).data();
    if (!fast[lane]) {
      const double eta = human_noise[lane] * (2.0 * uniform_open(w[2]) - 1.0);
      double theta_p = agent.theta(lane, 0);
      if (rbf_grid_ > 0) {
        rbf_features(rbf_grid_, screen[lane], px, py, phi);
        theta_p = 0.0;
        const double* weights = agent.theta.row(lane).data();
        for (int h = 0; h < params; ++h) theta_p += weights[h] * phi[h];
      }
      const double psi = twist_at(lane, px, py) + eta - theta_p;  // Eqs. 5.1–5.3
      c = std::cos(psi);
      s = std::sin(psi);
    }
    const Vec2 mean = angle_policy_mean(c, s, d);
    const double sd = agent.sigma_sqrt[lane];
    const double ax = mean.x + sd * noise_x, ay = mean.y + sd * noise_y;

    const double l = screen[lane];
    const double nx = std::clamp(px + dt[lane] * ax, 0.0, l);  // Eq. 5.4, walls clamp
    const double ny = std::clamp(py + dt[lane] * ay, 0.0, l);
    const double moved = std::sqrt((nx - px) * (nx - px) + (ny - py) * (ny - py));
    const double new_dist2 = (qx - nx) * (qx - nx) + (qy - ny) * (qy - ny);
    // Eq. 5.5; pinned (no motion) earns 0.
    lanes_.reward[lane] = moved > 1e-12 ? 1.0 + (dist - std::sqrt(new_dist2)) / moved : 0.0;
    lanes_.done[lane] = new_dist2 <= reach2[lane];
    cursor_x[lane] = nx;
    cursor_y[lane] = ny;

    // ∂ log π/∂θ = (∂μ/∂θ)ᵀ (a − μ)/Σ with a − μ = √Σ·ε.
    const double score = angle_policy_score(c, s, d, {noise_x / sd, noise_y / sd});
    double* z = agent.score.row(lane).data();
    if (rbf_grid_ > 0) {
      for (int h = 0; h < params; ++h) z[h] += phi[h] * score;
    } else {
      z[0] += score;
    }
  }
}

}  // namespace hmco
