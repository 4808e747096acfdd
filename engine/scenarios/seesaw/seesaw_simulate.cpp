#include "engine/scenarios/seesaw/seesaw_simulate.hpp"

#include <limits>
#include <stdexcept>

#include "engine/scenarios/seesaw/seesaw_dynamics.hpp"

namespace hmco {

SeesawRollout simulate_seesaw(const CellOptions& cell, const std::vector<double>& theta, int steps, double angle0) {
  if (static_cast<int>(theta.size()) != total_params(cell))
    throw std::invalid_argument("simulate_seesaw: expected " + std::to_string(total_params(cell)) + " parameters");
  const SeesawOptions& o = seesaw_options(cell);
  double kp = o.human_kp, kd = o.human_kd;
  std::size_t column = 0;
  for (const AgentOptions& a : cell.agents) {
    double gain[2] = {a.fixed_kp, a.fixed_kd};
    for (int g : a.learns) gain[g] = theta[column++];
    kp += gain[0];
    kd += gain[1];
  }
  const double zeta = seesaw_damping_ratio(kp, kd, o.inertia);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SeesawRollout r;
  double phi = angle0, omega = 0.0;
  r.time.push_back(0.0);
  r.angle.push_back(phi);
  r.rate.push_back(omega);
  r.torque.push_back(0.0);
  r.zeta.push_back(nan);
  r.reward.push_back(nan);
  for (int k = 1; k <= steps; ++k) {
    const double torque = -kp * phi - kd * omega;
    seesaw_advance(o.inertia, cell.learning.dt, torque, &phi, &omega);
    r.time.push_back(k * cell.learning.dt);
    r.angle.push_back(phi);
    r.rate.push_back(omega);
    r.torque.push_back(torque);
    r.zeta.push_back(zeta);
    r.reward.push_back(seesaw_reward(zeta, phi));
  }
  return r;
}

}  // namespace hmco
