#include "engine/scenarios/seesaw.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/scenarios/seesaw_dynamics.hpp"

namespace hmco {
namespace {
constexpr int kMaxNormals = 32;  // 8 Philox blocks: far more agents × gains than a study uses
}

SeesawScenario::SeesawScenario(Lanes* lanes) : lanes_(*lanes) {
  const int n = lanes_.count;
  for (Eigen::ArrayXd* a : {&angle, &rate, &inertia, &dt, &human_kp, &human_kd, &human_noise, &fall_angle})
    a->setZero(n);
  const CellOptions& cell = *lanes_.cell.at(0);
  const int agents = static_cast<int>(cell.agents.size());
  fixed_gain.setZero(n, 2 * agents);
  gain_exploration.setZero(n, agents);
  normal_pairs.setZero(n);
  for (const AgentOptions& a : cell.agents) {
    std::array<int, 2> columns{-1, -1};
    for (std::size_t i = 0; i < a.learns.size(); ++i) columns[a.learns[i]] = static_cast<int>(i);
    param_of_gain_.push_back(columns);
  }
  if (2 * static_cast<int>(cell.agents.size()) > kMaxNormals)
    throw std::invalid_argument("seesaw: at most " + std::to_string(kMaxNormals / 2) + " agents");
}

void SeesawScenario::draw_start(int lane, DrawPurpose purpose) {
  const SeesawOptions& o = lanes_.cell[lane]->seesaw;
  rate[lane] = 0.0;
  if (o.start == StartMode::kFixed) {
    angle[lane] = o.angle0;
    return;
  }
  const Philox4x32Block w = draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], purpose);
  angle[lane] = o.angle0_max * (2.0 * uniform_open(w[0]) - 1.0);
}

void SeesawScenario::start_run(int lane) {
  const CellOptions& cell = *lanes_.cell[lane];
  const SeesawOptions& o = cell.seesaw;
  inertia[lane] = o.inertia;
  dt[lane] = cell.learning.dt;
  human_kp[lane] = o.human_kp;
  human_kd[lane] = o.human_kd;
  human_noise[lane] = o.human_noise;
  fall_angle[lane] = o.fall_angle;
  int normals = 0;  // one per agent under action exploration, one per learned gain under gain exploration
  for (std::size_t a = 0; a < cell.agents.size(); ++a) {
    const AgentOptions& agent = cell.agents[a];
    fixed_gain(lane, 2 * a) = agent.fixed_kp;
    fixed_gain(lane, 2 * a + 1) = agent.fixed_kd;
    gain_exploration(lane, a) = agent.exploration == Exploration::kGain;
    normals += agent.exploration == Exploration::kGain ? static_cast<int>(agent.learns.size()) : 1;
  }
  normal_pairs[lane] = (normals + 1) / 2;
  draw_start(lane, DrawPurpose::kRunStart);
}

void SeesawScenario::start_episode(int lane) { draw_start(lane, DrawPurpose::kEpisodeStart); }

void SeesawScenario::step(int begin, int end) {
  const int agents = static_cast<int>(lanes_.agents.size());
  std::array<double, kMaxNormals> normal{};
  for (int lane = begin; lane < end; ++lane) {
    // Normal pair j comes from words (2j mod 4, +1) of block j/2: the same numbers whatever is drawn.
    for (int pair = 0; pair < normal_pairs[lane]; pair += 2) {
      const Philox4x32Block w =
          draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], step_block(pair / 2));
      box_muller(w[0], w[1], &normal[2 * pair], &normal[2 * pair + 1]);
      if (pair + 1 < normal_pairs[lane]) box_muller(w[2], w[3], &normal[2 * pair + 2], &normal[2 * pair + 3]);
    }
    const double phi = angle[lane], omega = rate[lane];
    double total_kp = human_kp[lane], total_kd = human_kd[lane];
    double torque = -human_kp[lane] * phi - human_kd[lane] * omega;  // Eq. 5.10
    if (human_noise[lane] > 0.0) {
      const Philox4x32Block w =
          draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], DrawPurpose::kHumanNoise);
      torque += human_noise[lane] * (2.0 * uniform_open(w[0]) - 1.0);
    }
    int next = 0;
    for (int a = 0; a < agents; ++a) {
      AgentLanes& agent = lanes_.agents[a];
      const double* theta = agent.theta.row(lane).data();
      double* z = agent.score.row(lane).data();
      const double sd = agent.sigma_sqrt[lane];
      double gain[2];
      for (int g = 0; g < 2; ++g) {
        const int col = param_of_gain_[a][g];
        gain[g] = col >= 0 ? theta[col] : fixed_gain(lane, 2 * a + g);
      }
      const double state[2] = {phi, omega};
      if (gain_exploration(lane, a) != 0.0) {
        // k̃ ~ N(k, Σ I) for the learned gains; ∇ log π = (k̃ − k)/Σ = ε/√Σ.
        for (int g = 0; g < 2; ++g) {
          const int col = param_of_gain_[a][g];
          if (col < 0) continue;
          const double eps = normal[next++];
          gain[g] += sd * eps;
          z[col] += eps / sd;
        }
        torque += -gain[0] * phi - gain[1] * omega;
      } else {
        // u ~ N(−k_p φ − k_d ω, Σ) (Eq. 5.11); ∂μ/∂k = −(φ, ω), so ∇ log π = −state·ε/√Σ.
        const double eps = normal[next++];
        torque += -gain[0] * phi - gain[1] * omega + sd * eps;
        for (int g = 0; g < 2; ++g) {
          const int col = param_of_gain_[a][g];
          if (col >= 0) z[col] += -state[g] * eps / sd;
        }
      }
      total_kp += gain[0];
      total_kd += gain[1];
    }
    const double zeta = seesaw_damping_ratio(total_kp, total_kd, inertia[lane]);
    double next_phi = phi, next_omega = omega;
    seesaw_advance(inertia[lane], dt[lane], torque, &next_phi, &next_omega);
    angle[lane] = next_phi;
    rate[lane] = next_omega;
    lanes_.zeta[lane] = zeta;
    lanes_.reward[lane] = seesaw_reward(zeta, next_phi);
    lanes_.done[lane] = fall_angle[lane] > 0.0 && std::fabs(next_phi) > fall_angle[lane];
  }
}

}  // namespace hmco
