#include "engine/scenarios/seesaw/seesaw.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/isa.hpp"
#include "engine/scenarios/seesaw/seesaw_human.hpp"

namespace hmco {

SeesawScenario::SeesawScenario(Lanes* lanes) : SeesawState(*lanes->cell.at(0)), lanes_(*lanes) {
  const int n = lanes_.count;
  table.allocate(n);
  const CellOptions& cell = *lanes_.cell.at(0);
  const int agents = static_cast<int>(cell.agents.size());
  int first_normal = 0;
  kernel_.agents.reserve(static_cast<std::size_t>(agents));  // one allocation (seesaw_registration.cpp memory)
  for (int a = 0; a < agents; ++a) {
    const AgentOptions& options = cell.agents[a];
    AgentLanes& learner = lanes_.agents[a];
    SeesawAgentArrays arrays;
    for (std::size_t i = 0; i < options.learns.size(); ++i)
      (options.learns[i] == 0 ? arrays.kp_column : arrays.kd_column) = static_cast<int>(i);
    arrays.params = learner.params;
    arrays.first_normal = first_normal;
    arrays.theta = learner.theta.data();
    arrays.score = learner.score.data();
    arrays.sigma_sqrt = learner.sigma_sqrt.data();
    arrays.fixed_kp = fixed_kp.data() + static_cast<std::ptrdiff_t>(a) * n;
    arrays.fixed_kd = fixed_kd.data() + static_cast<std::ptrdiff_t>(a) * n;
    arrays.gain_exploration = gain_exploration.data() + static_cast<std::ptrdiff_t>(a) * n;
    kernel_.agents.push_back(arrays);
    first_normal += static_cast<int>(options.learns.size());
  }
  kernel_.normal_pairs = (normals + 1) / 2;
  kernel_.normals_per_step = normals;
  kernel_.amortized = 4 % normals == 0;
  normal_cache_arrays_ = {n, normal_cache_.data(), refill_lane_.data(), refill_stream_.data(), refill_block_.data(),
                          refill_normals_.data()};
  kernel_.cache = &normal_cache_arrays_;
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
    const std::int64_t i = static_cast<std::int64_t>(a) * lanes_.count + lane;  // (agents × lanes)
    fixed_kp[i] = agent.fixed_kp;
    fixed_kd[i] = agent.fixed_kd;
    gain_exploration[i] = agent.exploration == Exploration::kGain ? 1.0 : 0.0;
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
