// The reach scenario's state, episode starts and step (README.md: the equations).
#include "reach.hpp"

#include <cmath>
#include <cstdint>

namespace reach {

using hmco::DrawPurpose;
using hmco::Philox4x32Block;

ReachScenario::ReachScenario(hmco::Lanes* lanes) : ReachState(*lanes->cell.at(0)), lanes_(*lanes) {
  table.allocate(lanes_.count);
}

void ReachScenario::start_run(int lane) {
  const hmco::CellOptions& cell = *lanes_.cell[lane];
  const ReachOptions& o = *cell.registered.get<ReachOptions>();
  inertia[lane] = o.inertia;
  friction[lane] = o.friction;
  human_stiffness[lane] = o.human_stiffness;
  human_damping[lane] = o.human_damping;
  human_noise[lane] = o.human_noise;
  effort[lane] = o.effort;
  dt[lane] = cell.learning.dt;
  delay_steps[lane] = static_cast<int>(std::lround(o.human_delay / cell.learning.dt));
  begin_episode(lane, DrawPurpose::kRunStart);
}

void ReachScenario::start_episode(int lane) { begin_episode(lane, DrawPurpose::kEpisodeStart); }

// At rest at q = 0; the target and the machine's gains for the episode from one block of the run's
// stream (words 0, 1: the two normals ε; word 2: the target's offset), and the episode's score ε/√Σ.
void ReachScenario::begin_episode(int lane, DrawPurpose purpose) {
  const ReachOptions& o = *lanes_.cell[lane]->registered.get<ReachOptions>();
  const Philox4x32Block w = hmco::draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], purpose);
  double eps_k, eps_b;
  hmco::box_muller(w[0], w[1], &eps_k, &eps_b);
  goal[lane] = o.target + o.target_spread * (2.0 * hmco::uniform_open(w[2]) - 1.0);
  hmco::AgentLanes& machine = lanes_.agents[0];
  const double sd = machine.sigma_sqrt[lane];
  stiffness[lane] = machine.theta(lane, 0) + sd * eps_k;
  damping[lane] = machine.theta(lane, 1) + sd * eps_b;
  machine.score(lane, 0) += eps_k / sd;  // (k̃ − θ)/Σ
  machine.score(lane, 1) += eps_b / sd;
  angle[lane] = rate[lane] = 0.0;
  history_angle[static_cast<std::int64_t>(lane) * kHistory] = 0.0;
  history_rate[static_cast<std::int64_t>(lane) * kHistory] = 0.0;
}

void ReachScenario::step(int begin, int end) {
  for (int lane = begin; lane < end; ++lane) {
    const int k = lanes_.episode_steps[lane];
    const std::int64_t row = static_cast<std::int64_t>(lane) * kHistory;
    const int seen = k >= delay_steps[lane] ? k - delay_steps[lane] : 0;  // before the episode: its start
    const double seen_angle = history_angle[row + seen % kHistory], seen_rate = history_rate[row + seen % kHistory];
    double noise = 0.0;
    if (human_noise[lane] > 0.0) {
      const Philox4x32Block w =
          hmco::draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], DrawPurpose::kHumanNoise);
      noise = human_noise[lane] * (2.0 * hmco::uniform_open(w[0]) - 1.0);
    }
    const double human = human_stiffness[lane] * (goal[lane] - seen_angle) - human_damping[lane] * seen_rate + noise;
    const double machine = stiffness[lane] * (goal[lane] - angle[lane]) - damping[lane] * rate[lane];
    rate[lane] += dt[lane] * (human + machine - friction[lane] * rate[lane]) / inertia[lane];
    angle[lane] += dt[lane] * rate[lane];  // semi-implicit Euler
    history_angle[row + (k + 1) % kHistory] = angle[lane];
    history_rate[row + (k + 1) % kHistory] = rate[lane];
    const double error = goal[lane] - angle[lane];
    lanes_.reward[lane] = -(error * error + effort[lane] * machine * machine) * dt[lane];
    lanes_.done[lane] = 0;
  }
}

}  // namespace reach
