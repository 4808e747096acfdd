#pragma once
// Direct shared control of a seesaw (SPEC §6.2–§6.3, thesis §5.2–§5.3): the torques of a fixed
// human PD controller and of one or more learning agents sum on a beam of inertia J. Each agent
// owns some gains (kp, kd) and learns them by a Gaussian policy over its torque (action
// exploration, Eq. 5.11) or over the gains themselves (gain exploration).
#include <Eigen/Core>
#include <array>
#include <vector>

#include "engine/rng.hpp"
#include "engine/scenarios/scenario.hpp"

namespace hmco {

class SeesawScenario final : public Scenario {
 public:
  explicit SeesawScenario(Lanes* lanes);
  void start_run(int lane) override;
  void start_episode(int lane) override;
  void policy_changed(int) override {}
  void step(int begin, int end) override;

  // Environment state is public, as in MuJoCo's mjData: tests and tools read and set it.
  Eigen::ArrayXd angle;             // beam angle φ [rad] (lanes)
  Eigen::ArrayXd rate;              // angular rate ω [rad/s] (lanes)

  // Cell constants copied at run start (read by step).
  Eigen::ArrayXd inertia;           // J [kg m²] (lanes)
  Eigen::ArrayXd dt;                // Δt [s] (lanes)
  Eigen::ArrayXd human_kp, human_kd;  // fixed human gains (lanes)
  Eigen::ArrayXd human_noise;       // human torque noise amplitude [N m] (lanes)
  Eigen::ArrayXd fall_angle;        // |φ| beyond this ends the episode; 0 = never [rad] (lanes)
  RowArray fixed_gain;              // gain g of agent a when not learned: column 2a + g (lanes × 2A)
  RowArray gain_exploration;        // 1 = agent a explores in gain space: column a (lanes × A)
  Eigen::ArrayXi normal_pairs;      // Box–Muller pairs of exploration normals per step (lanes)

 private:
  void draw_start(int lane, DrawPurpose purpose);

  Lanes& lanes_;
  // param_of_gain_[a][g]: θ column of gain g (0 = kp, 1 = kd) of agent a, or −1 when fixed.
  std::vector<std::array<int, 2>> param_of_gain_;
};

}  // namespace hmco
