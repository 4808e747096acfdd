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
#include "engine/scenarios/seesaw/seesaw_state.hpp"

namespace hmco {

class SeesawScenario final : public Scenario, public SeesawState {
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

  // The per-lane state (seesaw_state.hpp), public as in MuJoCo's mjData: tests and tools read and set it.
  const LaneState* lane_state() const override { return &table; }
  Isa isa = active_isa();           // instruction-set level of the kernel (tests set it)

 private:
  void draw_start(int lane, DrawPurpose purpose);

  Lanes& lanes_;
  NormalCacheArrays normal_cache_arrays_;  // pointers into the amortised draws' arrays
  SeesawKernelArrays kernel_;       // pointers into the arrays above and into Lanes
  int noisy_lanes_ = 0;             // lanes whose human has torque noise
  int falling_lanes_ = 0;           // lanes with a fall angle (episodes that can end early)
  int adapting_lanes_ = 0;          // lanes whose human adapts
};

}  // namespace hmco
