#pragma once
// One joystick step for lanes [begin, end) with ψ given per lane (cos ψ, sin ψ): samples the
// action, moves the cursor with the walls' clamp, and writes the reward (Eq. 5.5), the squared
// distance left to the target and ∂ log π/∂θ of the step. Branch-free over raw arrays so that it
// vectorises; compiled per instruction-set level, all levels bit-identical (engine/isa.hpp).
#include <cstdint>

#include "engine/isa.hpp"

namespace hmco {

// The kernel's arrays (MuJoCo style: meaning, units and shape per field). Every array is indexed by
// lane, (lanes) long; the kernel reads and writes lanes [begin, end) only. Inputs are const.
struct JoystickKernelArrays {
  std::uint64_t seed = 0;                    // study seed, the Philox key (engine/MODEL.md §2a)
  const std::uint64_t* stream = nullptr;     // Philox stream id of the lane's run (lanes)
  const std::uint64_t* position = nullptr;   // draw position = environment steps of the run so far (lanes)
  const double* cos_psi = nullptr;           // cos ψ, ψ = β(p) + η − θ(p) the net rotation of the command (lanes)
  const double* sin_psi = nullptr;           // sin ψ (lanes)
  const double* sigma_sqrt = nullptr;        // √Σ, the std of the exploration noise on the action (lanes)
  const double* dt = nullptr;                // Δt, the time step [s] (lanes)
  const double* screen = nullptr;            // L, side of the square screen; the cursor stays in [0, L]² (lanes)
  const double* target_x = nullptr;          // target q [units] (lanes)
  const double* target_y = nullptr;
  double* cursor_x = nullptr;                // in/out: cursor p, before → after the step [units] (lanes)
  double* cursor_y = nullptr;
  double* reward = nullptr;                  // out: r of the step (Eq. 5.5); 0 when the cursor is pinned (lanes)
  double* remaining2 = nullptr;              // out: ‖q − p'‖² after the step [units²], for the reach test (lanes)
  double* score = nullptr;                   // out: ∂ log π/∂θ of the step at the pre-step cursor (lanes)
};

void joystick_step_kernel(Isa isa, const JoystickKernelArrays& arrays, int begin, int end);

// The same with the arrays as arguments, in the struct's order (cpsi = cos_psi, spsi = sin_psi,
// sd = sigma_sqrt, dts = dt, side = screen, tx/ty = target_x/y, cx/cy = cursor_x/y, score_out = score).
void joystick_step_kernel(Isa isa, int begin, int end, std::uint64_t seed, const std::uint64_t* stream,
                          const std::uint64_t* position, const double* cpsi, const double* spsi, const double* sd,
                          const double* dts, const double* side, const double* tx, const double* ty, double* cx,
                          double* cy, double* reward, double* remaining2, double* score_out);

}  // namespace hmco
