#pragma once
// Direct shared control of a seesaw (engine/MODEL.md §6.2–§6.3, thesis §5.2–§5.3): the torques of a fixed
// human PD controller and of one or more learning agents sum on a beam of inertia J. Each agent
// owns some gains (kp, kd) and learns them by a Gaussian policy over its torque (action
// exploration, Eq. 5.11) or over the gains themselves (gain exploration). The arithmetic of a step
// is in seesaw_kernel.cpp (vectorised); this class owns the state and the episode starts.
#include <Eigen/Core>
#include <vector>

#include "engine/isa.hpp"
#include "engine/rng.hpp"
#include "engine/scenarios/scenario.hpp"
#include "engine/scenarios/seesaw/seesaw_kernel.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"

namespace hmco {

class SeesawScenario final : public Scenario {
 public:
  explicit SeesawScenario(Lanes* lanes);
  void start_run(int lane) override;
  void start_episode(int lane) override;
  void policy_changed(int) override {}
  void step(int begin, int end) override;
  void end_episode(int lane) override;           // the adapting human's update (engine/MODEL.md §6.4)
  // The output slots of its registration (seesaw_registration.cpp): ζ per step, the human's k_ph.
  static constexpr int kZetaSlot = 0;      // Lanes::step_outputs
  static constexpr int kHumanKpState = 0;  // output_state
  double output_state(int output, int lane) const override;  // k_ph (read only where the human adapts)

  // Environment state is public, as in MuJoCo's mjData: tests and tools read and set it.
  Eigen::ArrayXd angle;             // beam angle φ [rad] (lanes)
  Eigen::ArrayXd rate;              // angular rate ω [rad/s] (lanes)

  // Cell constants copied at run start (read by step).
  Eigen::ArrayXd inertia;           // J [kg m²] (lanes)
  Eigen::ArrayXd dt;                // Δt [s] (lanes)
  Eigen::ArrayXd human_kp, human_kd;  // fixed human gains (lanes)
  Eigen::ArrayXd human_noise;       // human torque noise amplitude [N m] (lanes)
  Eigen::ArrayXd fall_angle;        // |φ| beyond this ends the episode; 0 = never [rad] (lanes)
  std::vector<Eigen::ArrayXd> fixed_kp, fixed_kd;  // per agent: the gains it does not learn (lanes)
  std::vector<Eigen::ArrayXd> gain_exploration;    // per agent: 1 = explores in gain space (lanes)
  // The adapting human (engine/MODEL.md §6.4; engine/scenarios/seesaw/seesaw_human.hpp).
  Eigen::ArrayXd human_adapts;      // 1 = the lane's human adapts after every episode (lanes)
  Eigen::ArrayXd episode_abs_angle; // Σ |φ'| over the episode's steps so far [rad] (lanes)
  Isa isa = active_isa();           // instruction-set level of the kernel (tests set it)

 private:
  void draw_start(int lane, DrawPurpose purpose);

  Lanes& lanes_;
  NormalCache normal_cache_;        // amortised draws: each lane's block of four normals
  SeesawKernelArrays kernel_;       // pointers into the arrays above and into Lanes
  Eigen::ArrayXd normals_;          // exploration normals of the step (normals × lanes)
  Eigen::ArrayXd torque_, total_kp_, total_kd_, noise_torque_;  // step scratch (lanes)
  int noisy_lanes_ = 0;             // lanes whose human has torque noise
  int falling_lanes_ = 0;
  int adapting_lanes_ = 0;          // lanes whose human adapts           // lanes with a fall angle (episodes that can end early)
};

}  // namespace hmco
