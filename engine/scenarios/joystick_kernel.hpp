#pragma once
// One joystick step for lanes [begin, end) with ψ given per lane (cos ψ, sin ψ): samples the
// action, moves the cursor with the walls' clamp, and writes the reward (Eq. 5.5), the squared
// distance left to the target and ∂ log π/∂θ of the step. Branch-free over raw arrays so that it
// vectorises; compiled per instruction-set level, all levels bit-identical (engine/isa.hpp).
// Arrays are per lane, indexed by lane.
#include <cstdint>

#include "engine/isa.hpp"

namespace hmco {

void joystick_step_kernel(Isa isa, int begin, int end, std::uint64_t seed, const std::uint64_t* stream,
                          const std::uint64_t* position, const double* cpsi, const double* spsi, const double* sd,
                          const double* dts, const double* side, const double* tx, const double* ty, double* cx,
                          double* cy, double* reward, double* remaining2, double* score_out);

}  // namespace hmco
