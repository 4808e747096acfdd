#pragma once
// One seesaw step for lanes [begin, end): exploration normals, every controller's torque and
// applied gains, the agents' scores, semi-implicit Euler, ζ and the reward. Branch-free passes
// over per-lane arrays that vectorise; compiled per instruction-set level, all bit-identical
// (engine/isa.hpp). Pointers index lanes; `stride` arrays index lane·stride + column.
#include <cstdint>
#include <vector>

#include "engine/amortized_normals.hpp"
#include "engine/isa.hpp"

namespace hmco {

struct SeesawAgentArrays {
  int kp_column = -1, kd_column = -1;  // θ column of each gain, −1 = fixed (not learned)
  int params = 0;                   // H of the agent: the stride of theta and score
  int first_normal = 0;             // index of the agent's first exploration normal
  const double* theta = nullptr;    // (lanes × H)
  double* score = nullptr;          // z (lanes × H)
  const double* sigma_sqrt = nullptr;  // √Σ (lanes)
  const double* fixed_kp = nullptr;    // gains not learned (lanes)
  const double* fixed_kd = nullptr;
  const double* gain_exploration = nullptr;  // 1 = explore in gain space, 0 = in the torque (lanes)
};

struct SeesawKernelArrays {
  std::uint64_t seed = 0;
  const std::uint64_t* stream = nullptr;    // Philox stream id (lanes)
  const std::uint64_t* position = nullptr;  // draw position = steps of the run so far (lanes)
  int normal_pairs = 0;             // Box–Muller pairs drawn per step, same for every lane
  double* normals = nullptr;        // scratch: normal j of lane l at j·lanes + l
  int lanes = 0;                    // stride of `normals`
  // Amortised draws (engine/amortized_normals.hpp) when the step's normal count N divides 4.
  int normals_per_step = 0;         // N
  bool amortized = false;           // N ∈ {1, 2, 4}
  const NormalCacheArrays* cache = nullptr;
  const double* human_kp = nullptr;
  const double* human_kd = nullptr;
  const double* human_torque_noise = nullptr;  // this step's human noise torque, or null (lanes)
  const double* inertia = nullptr;
  const double* dt = nullptr;
  double* angle = nullptr;          // φ (lanes)
  double* rate = nullptr;           // ω (lanes)
  double* torque = nullptr;         // scratch: Σ torques (lanes)
  double* total_kp = nullptr;       // scratch: Σ applied k_p (lanes)
  double* total_kd = nullptr;       // scratch: Σ applied k_d (lanes)
  double* reward = nullptr;         // out (lanes)
  double* zeta = nullptr;           // out (lanes)
  std::vector<SeesawAgentArrays> agents;
};

void seesaw_step_kernel(Isa isa, const SeesawKernelArrays& arrays, int begin, int end);

}  // namespace hmco
