#include "engine/scenarios/seesaw/seesaw.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/isa.hpp"
#include "engine/scenarios/seesaw/seesaw_human.hpp"

namespace hmco {

SeesawScenario::SeesawScenario(Lanes* lanes) : lanes_(*lanes), normal_cache_(lanes->count) {
  const int n = lanes_.count;
  for (Eigen::ArrayXd* a : {&angle, &rate, &inertia, &dt, &human_kp, &human_kd, &human_noise, &fall_angle, &torque_,
                            &total_kp_, &total_kd_, &noise_torque_, &human_adapts, &episode_abs_angle})
    a->setZero(n);
  const CellOptions& cell = *lanes_.cell.at(0);
  const int agents = static_cast<int>(cell.agents.size());
  fixed_kp.assign(agents, Eigen::ArrayXd::Zero(n));
  fixed_kd.assign(agents, Eigen::ArrayXd::Zero(n));
  gain_exploration.assign(agents, Eigen::ArrayXd::Zero(n));
  inertia.setOnes();  // lanes without a run stay finite when stepped
  dt.setConstant(cell.learning.dt);

  // Every agent owns as many exploration normals as it learns gains (action exploration uses the
  // first), so the count per step is the same in every lane and cell of the study.
  int normals = 0;
  for (int a = 0; a < agents; ++a) {
    const AgentOptions& options = cell.agents[a];
    AgentLanes& learner = lanes_.agents[a];
    SeesawAgentArrays arrays;
    for (std::size_t i = 0; i < options.learns.size(); ++i)
      (options.learns[i] == 0 ? arrays.kp_column : arrays.kd_column) = static_cast<int>(i);
    arrays.params = learner.params;
    arrays.first_normal = normals;
    arrays.theta = learner.theta.data();
    arrays.score = learner.score.data();
    arrays.sigma_sqrt = learner.sigma_sqrt.data();
    arrays.fixed_kp = fixed_kp[a].data();
    arrays.fixed_kd = fixed_kd[a].data();
    arrays.gain_exploration = gain_exploration[a].data();
    kernel_.agents.push_back(arrays);
    normals += static_cast<int>(options.learns.size());
  }
  kernel_.normal_pairs = (normals + 1) / 2;
  kernel_.normals_per_step = normals;
  kernel_.amortized = 4 % normals == 0;
  normals_.setZero(std::max(2 * kernel_.normal_pairs, 4) * n);
  kernel_.cache = &normal_cache_.arrays();
  kernel_.normals = normals_.data();
  kernel_.lanes = n;
  kernel_.seed = lanes_.seed;
  kernel_.stream = lanes_.stream_id.data();
  kernel_.position = lanes_.run_steps.data();
  kernel_.human_kp = human_kp.data();
  kernel_.human_kd = human_kd.data();
  kernel_.inertia = inertia.data();
  kernel_.dt = dt.data();
  kernel_.angle = angle.data();
  kernel_.rate = rate.data();
  kernel_.torque = torque_.data();
  kernel_.total_kp = total_kp_.data();
  kernel_.total_kd = total_kd_.data();
  kernel_.reward = lanes_.reward.data();
  kernel_.zeta = lanes_.step_outputs[kZetaSlot].data();
}

void SeesawScenario::draw_start(int lane, DrawPurpose purpose) {
  const SeesawOptions& o = seesaw_options(*lanes_.cell[lane]);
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
  const SeesawOptions& o = seesaw_options(cell);
  inertia[lane] = o.inertia;
  dt[lane] = cell.learning.dt;
  human_kp[lane] = o.human_kp;
  human_kd[lane] = o.human_kd;
  noisy_lanes_ += (o.human_noise > 0.0) - (human_noise[lane] > 0.0);
  human_noise[lane] = o.human_noise;
  falling_lanes_ += (o.fall_angle > 0.0) - (fall_angle[lane] > 0.0);
  if (o.fall_angle <= 0.0) lanes_.done[lane] = 0;
  fall_angle[lane] = o.fall_angle;
  const double adapts = seesaw_human(cell) ? 1.0 : 0.0;
  adapting_lanes_ += (adapts > 0.0) - (human_adapts[lane] > 0.0);
  human_adapts[lane] = adapts;
  episode_abs_angle[lane] = 0.0;
  for (std::size_t a = 0; a < cell.agents.size(); ++a) {
    const AgentOptions& agent = cell.agents[a];
    fixed_kp[a][lane] = agent.fixed_kp;
    fixed_kd[a][lane] = agent.fixed_kd;
    gain_exploration[a][lane] = agent.exploration == Exploration::kGain ? 1.0 : 0.0;
  }
  draw_start(lane, DrawPurpose::kRunStart);
}

void SeesawScenario::start_episode(int lane) { draw_start(lane, DrawPurpose::kEpisodeStart); }

void SeesawScenario::end_episode(int lane) {
  if (human_adapts[lane] == 0.0) return;
  const SeesawHumanOptions& h = *seesaw_human(*lanes_.cell[lane]);
  const double steps = lanes_.episode_steps[lane];
  const double error = steps > 0 ? episode_abs_angle[lane] / steps : 0.0;  // E_n, engine/MODEL.md §6.4
  human_kp[lane] = adapt_human_kp(h, human_kp[lane], error);
  episode_abs_angle[lane] = 0.0;
}

double SeesawScenario::output_state(int /*output*/, int lane) const { return human_kp[lane]; }  // kHumanKpState

void SeesawScenario::step(int begin, int end) {
  kernel_.human_torque_noise = nullptr;
  if (noisy_lanes_ > 0) {
    for (int lane = begin; lane < end; ++lane) {
      const Philox4x32Block w =
          draw_block(lanes_.seed, lanes_.stream_id[lane], lanes_.run_steps[lane], DrawPurpose::kHumanNoise);
      noise_torque_[lane] = human_noise[lane] * (2.0 * uniform_open(w[0]) - 1.0);
    }
    kernel_.human_torque_noise = noise_torque_.data();
  }
  seesaw_step_kernel(isa, kernel_, begin, end);
  if (adapting_lanes_ > 0)  // E_n's sum: |φ'| of every step (a lane without adaptation never reads it)
    for (int lane = begin; lane < end; ++lane) episode_abs_angle[lane] += std::fabs(angle[lane]);
  if (falling_lanes_ == 0) return;  // no lane can fall: done stays 0
  for (int lane = begin; lane < end; ++lane)
    lanes_.done[lane] = fall_angle[lane] > 0.0 && std::fabs(angle[lane]) > fall_angle[lane];
}

}  // namespace hmco
